nodes:
  t: {type: seq.range, params: {count: 3}}
  s: {type: seq.slice, in: {frames: t.values}, params: {step: 0}}
