# The bad value is written here, in the include's vars:; the error points here, not at lib/size_param.yaml's param.
include:
  sub:
    file: lib/size_param.yaml
    vars: {size: abc}
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
