nodes:
  n: {type: map.blur, in: [m.map]}
  m: {type: map.noise}
