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
# the procedural face's expressions by Eq. 11 — or, a glTF face with morph
# targets of its own (ARKit's 52, say) that the animation moves, performs
# them with those (`target_expressions`: auto, own, borrowed).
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
  target_expressions: auto  # a face with morph targets: own (perform with them) | borrowed (Eq. 11) | auto (own where the animation moves any)
  performance: !path ""          # from the including graph
  performance_timecode_fps: 60
  performance_clip: ""
  performance_seconds: 0
include:
  borrowed:
    file: borrowed_expressions.yaml
    in: {given.mesh: own.neutral, given.source_vertex: neutral.source_vertex,   # landmarks are the file's indices
         model.source_vertex: neutral.source_vertex,                            # and are written as such
         donor_registered.source: own.neutral, expression_faces.reference: own.neutral,
         donor_faces.expression: own.borrowed}                                  # none where the face performs itself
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
  # A face with morph targets of its own performs the animation with them;
  # else the donor's animation goes on to be borrowed (Eq. 11). One route runs.
  own:
    type: mesh.morph_animation
    in: {mesh: neutral.face, expressions: borrowed.expressions}
    params: {use: "${target_expressions}", keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}",
             performance: "${performance}", timecode_fps: "${performance_timecode_fps}", clip: "${performance_clip}",
             seconds: "${performance_seconds}"}
  faces: {type: seq.concat, in: {first: own.faces, second: borrowed.faces}}

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: borrowed.model
  neutral: own.neutral
  pieces: neutral.pieces              # what is not the face (empty for most targets)
  pieces_metrics: neutral.metrics
  faces: faces.frames
  own_expression_metrics: own.metrics   # morph_targets, morph_own, morph_frames, ...
  expression_metrics: borrowed.expression_metrics
  expressions: borrowed.expressions
  landmarks: borrowed.landmarks
  landmark_render: borrowed.landmark_render
  donor_registration: borrowed.donor_registration   # where expressions are borrowed: the donor's fit onto the face
