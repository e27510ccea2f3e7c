include:
  sub:
    file: lib/ok.yaml
    in: [n.map]
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
