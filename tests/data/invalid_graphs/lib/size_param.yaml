# A sub-graph whose param takes its value from a var.
vars:
  size: 8
nodes:
  n: {type: map.noise, params: {size: "${size}"}}
outputs:
  map: n.map
