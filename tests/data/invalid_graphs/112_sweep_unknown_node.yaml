nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  grid:
    m.size: [8, 16]
