nodes:
  n: {type: map.noise, parms: {size: 8}}
