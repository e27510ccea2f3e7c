include:
  g: lib/ok.yaml
nodes:
  b: {type: map.blur, in: {map: g.nothing}}
