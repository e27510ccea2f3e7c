nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  grid:
    n.size: 8
