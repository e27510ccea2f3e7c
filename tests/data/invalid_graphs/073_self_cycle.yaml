nodes:
  b: {type: map.blur, in: {map: b.map}}
