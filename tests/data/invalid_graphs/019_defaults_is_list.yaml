defaults: [map.noise]
nodes:
  n: {type: map.noise, params: {size: 8}}
