nodes:
  n: {type: map.noise, params: {octaves: 17}}
