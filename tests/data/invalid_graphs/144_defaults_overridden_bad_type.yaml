# Every node overrides the default, which is still checked where it is written.
defaults:
  map.blur: {sigma: abc}
nodes:
  n: {type: map.noise, params: {size: 8}}
  b: {type: map.blur, in: {map: n.map}, params: {sigma: 2}}
