nodes:
  n: {type: map.noise, params: [8]}
