# The face lib/borrowed_expressions.yaml finds a mesh's landmarks with
# (landmark_reference: donor, the default): the procedural donor itself. It
# finds them on faces like it (procedural faces, the bundled head) within a
# few millimetres; on real faces its forehead and chin tilt it and they come
# out about 1 cm off (face.complete_landmarks stops, saying so).
vars:
  rows: 108
nodes:
  model: {type: face.procedural, params: {rows: "${rows}"}}
outputs:
  model: model.model
