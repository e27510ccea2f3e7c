include:
  g: 097_include_self.yaml
nodes:
  n: {type: map.noise, params: {size: 8}}
