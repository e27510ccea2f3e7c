# The included file's interface names a node it lacks; nothing connects to that entry.
include:
  sub: lib/interface_missing_node.yaml
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
