nodes:
  n: {type: map.noise, params: {size: {w: 8}}}
