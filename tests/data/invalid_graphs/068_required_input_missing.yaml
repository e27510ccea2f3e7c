nodes:
  b: {type: map.blur}
