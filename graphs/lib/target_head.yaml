# A whole-head target for graphs/lib/wrinkle_target.yaml, made from the
# bundled data: a procedural face of `rows` rows and another identity
# (`head_identity`) closed into a head (mesh.close_into_head: scalp,
# temples, the back of the head, under the jaw), the shape of a scanned
# bust. No landmarks are given: lib/borrowed_expressions.yaml finds them
# without markers and gives the head the procedural face's expressions by
# Eq. 11. The face region takes the expression and the wrinkles; the rest of
# the head stays.
#
#   furrow run graphs/transfer.yaml --out X --set target=head
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  head_identity: [-0.5, 0.7, -0.3, 0.4, 0.6, -0.4]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
nodes:
  face_model: {type: face.procedural, params: {rows: "${rows}"}}
  face:
    type: face.instance
    in: {model: face_model.model}
    params: {identity: "${head_identity}"}
  neutral: {type: mesh.close_into_head, in: {mesh: face.mesh}}
  pieces: {type: mesh.split_pieces, in: {mesh: neutral.mesh}}   # one piece: none besides the face
include:
  borrowed:
    file: borrowed_expressions.yaml
    vars: {target_name: procedural-head}
    in: {given.mesh: neutral.mesh, donor_registered.source: neutral.mesh, expression_faces.reference: neutral.mesh}

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: borrowed.model
  neutral: neutral.mesh
  pieces: pieces.pieces               # what is not the face (none here)
  faces: borrowed.faces
  expression_metrics: borrowed.expression_metrics
  expressions: borrowed.expressions
  landmarks: borrowed.landmarks
  landmark_render: borrowed.landmark_render
