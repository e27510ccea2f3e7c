nodes:
  n: {type: map.noise}
  s: {type: map.stats, in: {map: n.map}, params: {absolute: maybe}}
