include:
  sub: lib/interface_name_twice.yaml
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
