include:
  n: lib/ok.yaml
nodes:
  n: {type: map.noise, params: {size: 8}}
