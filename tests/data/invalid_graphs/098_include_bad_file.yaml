include:
  g: lib/broken.yaml
nodes:
  n: {type: map.noise, params: {size: 8}}
