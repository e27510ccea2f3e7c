# A sub-graph whose interface names a node it does not have.
nodes:
  n: {type: map.noise, params: {size: 8}}
outputs:
  map: n.map
  stale: gone.map
