nodes:
  "": {type: map.noise}
