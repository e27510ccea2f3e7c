# A target face for graphs/lib/wrinkle_target.yaml from a bare mesh file
# (OBJ or PLY, any face or whole head: a scan, another tool's model), the
# route for "this mesh, these expressions":
#
#   furrow run graphs/transfer.yaml --out X --set target=mesh --set target_mesh=scan.obj
#
# The mesh is cleaned on load (windings made consistent and outward, stray
# vertices dropped), split into its face piece and the rest (eyeballs,
# teeth, a mouth interior: carried back on at the end), its landmarks completed or found (lib/borrowed_expressions.yaml:
# `target_landmarks`, 68 vertex indices of the file in iBUG order, -1 where
# missing; none given: found without markers, roughly, with a picture
# X/<prefix>/landmark_render.png and the indices to correct), and it borrows
# the procedural face's expressions by Eq. 11.
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
  target_mesh: !path ""     # from the including graph
  target_landmarks: []      # from the including graph
  target_name: mesh
  target_landmarks_file: !path ""   # from the including graph
include:
  borrowed:
    file: borrowed_expressions.yaml
    in: {given.mesh: neutral.face, given.source_vertex: neutral.source_vertex,   # landmarks are the file's indices
         model.source_vertex: neutral.source_vertex,                             # and are written as such
         donor_registered.source: neutral.face, expression_faces.reference: neutral.face}
nodes:
  loaded: {type: mesh.load, params: {file: "${target_mesh}"}}
  # A mesh in pieces (eyeballs, teeth, a mouth interior beside the skin):
  # the face piece is the target; the rest go back on every frame at the end
  # (lib/wrinkle_target.yaml's whole), carried with the face part nearest.
  neutral:
    type: mesh.split_pieces
    # borrowed's landmark reference tells the face piece by its fit where no landmarks are given
    in: {mesh: loaded.mesh, source_vertex: loaded.source_vertex, reference: borrowed.landmark_reference}
    params: {landmarks: "${target_landmarks}", landmarks_file: "${target_landmarks_file}"}

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: borrowed.model
  neutral: neutral.face
  pieces: neutral.pieces              # what is not the face (empty for most targets)
  pieces_metrics: neutral.metrics
  faces: borrowed.faces
  expression_metrics: borrowed.expression_metrics
  expressions: borrowed.expressions
  landmarks: borrowed.landmarks
  landmark_render: borrowed.landmark_render
