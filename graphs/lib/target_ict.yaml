# A target face for graphs/lib/wrinkle_target.yaml: ICT-FaceKit's face
# region (quads, 9,409 vertices, its own 53 expression shapes) from
# ict_folder (relative to graphs/lib), with the same vars as
# target_procedural.yaml (`rows` is unused: the mesh is ICT's).
vars:
  rows: 0
  identity: [0.8, -0.5, 0.3, 0.6, -0.4, 0.5]
  keyframes: [neutral]
  performance: !path ""          # from the including graph: an ARKit CSV or a glTF clip played instead of the keyframes
  performance_timecode_fps: 60
  performance_clip: ""
  performance_seconds: 0
  transition: 0
  hold: 1
  fps: 30
  ict_folder: !path ""   # from the including graph
nodes:
  model:
    type: face.ict
    params: {folder: "${ict_folder}", identities: 20}
  neutral:
    type: face.instance
    in: {model: model.model}
    params: {identity: "${identity}"}
  expressions:
    type: face.expression_animation
    in: {model: model.model}
    params: {keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}",
             performance: "${performance}", timecode_fps: "${performance_timecode_fps}", clip: "${performance_clip}",
             seconds: "${performance_seconds}"}
  expression_faces:
    type: face.instance
    foreach: expression
    in: {model: model.model, expression: expressions.expressions}
    params: {identity: "${identity}"}

  # Where its landmarks are (all given: nothing to find), as every target shows them.
  landmarks: {type: face.complete_landmarks, in: {model: model.model, reference: model.model}}
  landmark_render: {type: render.mesh, in: {mesh: landmarks.marked}, params: {property: landmark, range: 1}}

  pieces: {type: mesh.split_pieces, in: {mesh: neutral.mesh}}   # one piece: none besides the face

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: model.model
  neutral: neutral.mesh
  pieces: pieces.pieces               # what is not the face (none here)
  faces: expression_faces.mesh
  expressions: expressions.expressions
  landmarks: landmarks                  # .landmarks, .residual, .marked, .metrics
  landmark_render: landmark_render.image
