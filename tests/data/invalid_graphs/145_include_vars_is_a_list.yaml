include:
  sub:
    file: lib/ok.yaml
    vars: [size, 4]
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
