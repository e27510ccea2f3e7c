nodes:
  n: {type: map.noise, params: {size: 8}}
  b: {type: map.blur, in: {map: [n.map]}}
