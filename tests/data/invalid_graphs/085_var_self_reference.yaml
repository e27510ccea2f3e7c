vars:
  a: "${a}"
nodes:
  n: {type: map.noise, params: {size: "${a}"}}
