nodes:
  n: {type: map.noise, params: {size: 8}}
outputs:
  o: {file: o.png}
