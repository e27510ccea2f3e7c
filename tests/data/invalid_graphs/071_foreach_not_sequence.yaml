nodes:
  n: {type: map.noise, params: {size: 8}}
  b: {type: map.blur, foreach: map, in: {map: n.map}}
