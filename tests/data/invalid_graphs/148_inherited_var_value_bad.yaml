# A var of the same name passed down (not set by the include): the error points at this file's vars:.
vars:
  size: 9999
include:
  sub: lib/size_param.yaml
nodes:
  blur: {type: map.blur, in: {map: sub.map}}
