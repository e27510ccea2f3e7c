nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  grids:
    n.size: [8]
