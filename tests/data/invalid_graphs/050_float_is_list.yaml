nodes:
  n: {type: map.noise, params: {persistence: [0.5]}}
