nodes:
  f: {type: face.ict, params: {folder: /usr}}
