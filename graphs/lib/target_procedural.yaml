# A target face for graphs/lib/wrinkle_target.yaml: the procedural face at
# another resolution (rows) and identity, performing `keyframes` (held
# `hold` frames, `transition` eased frames between; transition 0, hold 1:
# one frame per keyframe). Every target file has these vars and the
# outputs model, neutral, faces (seq<mesh>) and expressions. This one also
# knows its ground truth: true_wrinkles (face.wrinkles per expression,
# .detailed and .coarse), for comparing the transferred wrinkles.
vars:
  rows: 70
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  performance: !path ""          # from the including graph: an ARKit CSV or a glTF clip played instead of the keyframes
  performance_timecode_fps: 60
  performance_clip: ""
  performance_seconds: 0
  transition: 0
  hold: 1
  fps: 30
  age: 35            # the age of its true wrinkles (years)
nodes:
  model: {type: face.procedural, params: {rows: "${rows}"}}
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
  true_wrinkles:
    type: face.wrinkles
    foreach: expression
    in: {model: model.model, expression: expressions.expressions}
    params: {identity: "${identity}", age: "${age}"}
  # The same individual and expressions on the reference's resolution (108
  # rows): the truth as a picture can show it (at the target's own rows a
  # furrow spans two or three vertices and barely shades).
  dense_model: {type: face.procedural}
  dense_neutral:
    type: face.instance
    in: {model: dense_model.model}
    params: {identity: "${identity}"}
  dense_true_wrinkles:
    type: face.wrinkles
    foreach: expression
    in: {model: dense_model.model, expression: expressions.expressions}
    params: {identity: "${identity}", age: "${age}"}

  # Where its landmarks are (all given: nothing to find), as every target shows them.
  landmarks: {type: face.complete_landmarks, in: {model: model.model, reference: model.model}}
  landmark_render: {type: render.mesh, in: {mesh: landmarks.marked}, params: {property: landmark, range: 1}}

  pieces: {type: mesh.split_pieces, in: {mesh: neutral.mesh}}   # one piece: none besides the face

outputs:
  model: model.model
  neutral: neutral.mesh
  pieces: pieces.pieces               # what is not the face (none here)
  faces: expression_faces.mesh
  expressions: expressions.expressions
  true_wrinkles: true_wrinkles          # .detailed, .coarse
  dense_neutral: dense_neutral.mesh
  dense_true_wrinkles: dense_true_wrinkles
  landmarks: landmarks                  # .landmarks, .residual, .marked, .metrics
  landmark_render: landmark_render.image
