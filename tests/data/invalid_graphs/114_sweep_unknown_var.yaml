nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  grid:
    width: [8, 16]
