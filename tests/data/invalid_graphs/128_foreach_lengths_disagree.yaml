nodes:
  t: {type: seq.range, params: {count: 12}}
  u: {type: seq.range, params: {count: 24}}
  a: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 16}}
  b: {type: map.noise, foreach: z, in: {z: u.values}, params: {size: 16}}
  d: {type: map.diff, foreach: [a, b], in: {a: a.map, b: b.map}}
