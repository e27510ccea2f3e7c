nodes:
  n: {type: map.noise, params: {size: 0}}
