nodes:
  t: {type: seq.range, params: {count: 3}}
  n: {type: map.noise, foreach: {z: 1}, in: {z: t.values}}
