include:
  g: {file: lib/ok.yaml, vars: {sizee: 8}}
nodes:
  n: {type: map.noise, params: {size: 8}}
