nodes:
  a: {type: map.blur, in: {map: c.map}}
  b: {type: map.blur, in: {map: a.map}}
  c: {type: map.blur, in: {map: b.map}}
