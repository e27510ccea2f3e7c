nodes:
  n: {type: map.noise, params: {persistence: 1.5}}
