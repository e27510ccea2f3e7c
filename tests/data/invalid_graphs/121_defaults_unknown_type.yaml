defaults:
  map.noize: {size: 8}
nodes:
  n: {type: map.noise, params: {size: 8}}
