nodes:
  a: {type: map.noise, params: {size: 16}}
  b: {type: map.noise, params: {size: 32}}
  d: {type: map.diff, in: {a: a.map, b: b.map}}
