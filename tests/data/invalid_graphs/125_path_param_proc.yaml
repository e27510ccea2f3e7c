nodes:
  m: {type: mesh.load, params: {file: /proc/self/status}}
