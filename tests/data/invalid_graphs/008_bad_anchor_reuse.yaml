nodes:
  n: {type: map.noise, params: &a {size: 8}}
  m: {type: map.noise, params: *b}
