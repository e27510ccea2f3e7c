nodes:
  n: {type: map.noise, params: {size: 8}}
  m: {type: map.noise, params: {size: 4}}
outputs:
  map: n.map
  map: m.map
