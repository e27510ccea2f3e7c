include:
  g: lib/nope.yaml
nodes:
  n: {type: map.noise, params: {size: 8}}
