nodes:
  t: {type: seq.range, params: {count: 3}}
  n: {type: map.noise, foreach: w, in: {z: t.values}}
