nodes:
  n: {type: map.noise, params: {seed: -1}}
