nodes:
  - n: {type: map.noise}
  m: {type: map.noise}
