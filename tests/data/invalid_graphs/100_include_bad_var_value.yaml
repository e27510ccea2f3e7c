include:
  g: {file: lib/ok.yaml, vars: {size: 0}}
nodes:
  n: {type: map.noise, params: {size: 8}}
