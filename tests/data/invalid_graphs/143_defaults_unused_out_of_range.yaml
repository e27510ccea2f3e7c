# A defaults: entry no node takes is still checked where it is written.
defaults:
  map.noise: {octaves: 99}
nodes:
  r: {type: seq.range, params: {count: 3}}
