vars:
  a: &a [x, y]
  b: &b [*a, *a]
  a: [*b]
nodes:
  n: {type: map.noise, params: {size: 8}}
