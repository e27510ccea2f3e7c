nodes:
  n: {type: map.noise, params: {feature_size: 0.1}}
