nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  grid:
    n.sise: [8, 16]
