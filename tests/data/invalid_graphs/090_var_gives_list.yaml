vars:
  size: [1, 2]
nodes:
  n: {type: map.noise, params: {size: "${size}"}}
