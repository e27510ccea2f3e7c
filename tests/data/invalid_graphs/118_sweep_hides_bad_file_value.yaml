nodes:
  n: {type: map.noise, params: {size: -5}}
sweep:
  grid:
    n.size: [8, 16]
