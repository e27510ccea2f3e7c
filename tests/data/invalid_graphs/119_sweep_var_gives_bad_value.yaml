vars:
  size: 8
nodes:
  n: {type: map.noise, params: {size: "${size}"}}
sweep:
  grid:
    size: [8, 0]
