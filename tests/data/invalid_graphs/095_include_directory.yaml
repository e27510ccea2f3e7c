include:
  g: lib
nodes:
  n: {type: map.noise, params: {size: 8}}
