nodes:
  n: {type: map.noize}
