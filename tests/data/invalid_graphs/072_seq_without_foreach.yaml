nodes:
  t: {type: seq.range, params: {count: 3}}
  n: {type: map.noise, in: {z: t.values}}
