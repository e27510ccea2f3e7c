vars:
  a: "${b}"
  b: "${a}"
nodes:
  n: {type: map.noise, params: {size: "${a}"}}
