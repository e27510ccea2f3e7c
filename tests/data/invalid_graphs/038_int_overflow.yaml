nodes:
  n: {type: map.noise, params: {seed: 99999999999999999999999}}
