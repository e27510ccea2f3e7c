# A sub-graph whose interface says export: maybe.
nodes:
  n: {type: map.noise, params: {size: 8}}
outputs:
  map: {from: n.map, export: maybe}
