nodes:
  n: {type: map.noise, params: {size: 8}}
outputs:
  o: [n.map]
