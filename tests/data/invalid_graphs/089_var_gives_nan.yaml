vars:
  fs: .nan
nodes:
  n: {type: map.noise, params: {feature_size: "${fs}"}}
