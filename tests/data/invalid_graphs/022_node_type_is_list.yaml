nodes:
  n: {type: [map.noise]}
