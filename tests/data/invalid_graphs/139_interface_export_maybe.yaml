include:
  sub: lib/interface_export_maybe.yaml
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
