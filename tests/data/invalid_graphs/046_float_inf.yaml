nodes:
  n: {type: map.noise, params: {amplitude: .inf}}
