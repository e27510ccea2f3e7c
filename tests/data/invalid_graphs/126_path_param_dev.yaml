nodes:
  m: {type: mesh.load, params: {file: /dev/zero}}
