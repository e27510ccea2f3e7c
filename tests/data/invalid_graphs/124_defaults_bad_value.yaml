defaults:
  map.noise: {octaves: 99}
nodes:
  n: {type: map.noise}
