nodes:
  t: {type: seq.range, params: {count: 3}}
  b: {type: map.blur, in: {map: t.values}}
