vars:
  size: 0
nodes:
  n: {type: map.noise, params: {size: "${size}"}}
