nodes:
  t: {type: seq.range, params: {fps: 0}}
