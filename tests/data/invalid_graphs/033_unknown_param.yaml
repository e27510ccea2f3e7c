nodes:
  n: {type: map.noise, params: {sise: 8}}
