defaults:
  map.noise: {size: 0}
nodes:
  n: {type: map.noise, params: {seed: 2}}
