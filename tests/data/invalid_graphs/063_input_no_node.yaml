nodes:
  b: {type: map.blur, in: {map: nothing.map}}
