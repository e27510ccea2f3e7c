nodes:
  t: {type: seq.range, params: {count: 3}}
  s: {type: seq.split, in: {frames: t.values}}
  x: {type: seq.length, in: {frames: s}}
