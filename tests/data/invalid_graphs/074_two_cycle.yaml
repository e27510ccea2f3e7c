nodes:
  a: {type: map.blur, in: {map: b.map}}
  b: {type: map.blur, in: {map: a.map}}
