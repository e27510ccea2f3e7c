nodes:
  t: {type: seq.range, params: {count: 10}}
  s: {type: seq.slice, in: {frames: t.values}, params: {start: 2, step: 3}}
  a: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 8}}
  b: {type: map.noise, foreach: z, in: {z: s.frames}, params: {size: 8}}
  d: {type: map.diff, foreach: [a, b], in: {a: a.map, b: b.map}}
