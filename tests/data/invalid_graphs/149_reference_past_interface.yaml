# An included node reached by its id instead of through the include's interface (sub.map).
include:
  sub: lib/ok.yaml
nodes:
  blur: {type: map.blur, in: {map: sub/n.map}}
