# An interface-only output (export: false) must still name a real port.
nodes:
  n: {type: map.noise, params: {size: 8}}
outputs:
  map: n.map
  hidden: {from: n.mapp, export: false}
