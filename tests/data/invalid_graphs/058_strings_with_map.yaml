nodes:
  t: {type: seq.range, params: {count: 3}}
  n: {type: map.noise, foreach: z, in: {z: t.values}}
  s: {type: map.stats, foreach: map, in: {map: n.map}}
  g: {type: metrics.gather, in: {frames: s.metrics}, params: {stats: [mean, {x: 1}]}}
