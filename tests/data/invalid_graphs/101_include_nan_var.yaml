include:
  g: {file: lib/ok.yaml, vars: {size: .nan}}
nodes:
  n: {type: map.noise, params: {size: 8}}
