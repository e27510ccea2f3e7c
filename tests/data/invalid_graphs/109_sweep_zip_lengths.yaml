nodes:
  n: {type: map.noise, params: {size: 8}}
sweep:
  zip:
    n.size: [8, 16]
    n.seed: [1]
