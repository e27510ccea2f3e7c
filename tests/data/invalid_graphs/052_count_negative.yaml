nodes:
  t: {type: seq.range, params: {count: -3}}
