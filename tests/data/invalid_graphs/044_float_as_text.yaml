nodes:
  n: {type: map.noise, params: {feature_size: wide}}
