# A valid sub-graph the cases include.
vars:
  size: 8
nodes:
  n: {type: map.noise, params: {size: "${size}"}}
outputs:
  map: n.map
