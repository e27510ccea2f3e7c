defaults:
  map.noise: {sise: 8}
nodes:
  n: {type: map.noise, params: {size: 8}}
