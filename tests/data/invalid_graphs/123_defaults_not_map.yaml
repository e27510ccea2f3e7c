defaults:
  map.noise: 8
nodes:
  n: {type: map.noise, params: {size: 8}}
