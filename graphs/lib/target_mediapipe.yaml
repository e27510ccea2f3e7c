# A target face for graphs/lib/wrinkle_target.yaml: MediaPipe's canonical
# face (468 vertices, eyes and mouth closed over) from mediapipe_file
# (relative to graphs/lib). It has no expression shapes of its own, so it
# borrows the procedural face's: each keyframe is given to it by
# deformation transfer (Eq. 11) from a procedural face of `rows` rows and
# `identity`. Markers: the 18 of the iBUG 68 points that MediaPipe's
# numbering has (brows, nose, eye and mouth corners, lips, chin); -1 where
# it has none.
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
  mediapipe_file: !path ""   # from the including graph
nodes:
  neutral: {type: mesh.load, params: {file: "${mediapipe_file}"}}
  model:
    type: face.from_mesh
    in: {mesh: neutral.mesh, source_vertex: neutral.source_vertex}   # landmarks are the file's indices
    params:
      name: mediapipe-canonical
      #           0    1   2   3   4   5   6   7   8   9  10  11  12  13  14  15  16
      landmarks: [-1, -1, -1, -1, -1, -1, -1, -1, 152, -1, -1, -1, -1, -1, -1, -1, -1,
      #          17  18  19  20   21   22  23  24  25   26
                 70, -1, -1, -1, 107, 336, -1, -1, -1, 300,
      #           27  28  29 30  31  32 33  34  35
                 168, -1, -1, 1, -1, -1, 2, -1, -1,
      #          36  37  38   39   40  41   42  43  44   45  46  47
                 33, -1, -1, 133, -1, -1, 362, -1, -1, 263, -1, -1,
      #          48  49  50 51  52  53   54  55  56  57  58  59  60  61  62  63  64  65  66  67
                 61, -1, -1, 0, -1, -1, 291, -1, -1, 17, -1, -1, -1, -1, 13, -1, -1, -1, 14, -1]
  donor_model: {type: face.procedural, params: {rows: "${rows}"}}
  donor_neutral:
    type: face.instance
    in: {model: donor_model.model}
    params: {identity: "${identity}"}
  expressions:
    type: face.expression_animation
    in: {model: donor_model.model}
    params: {keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}"}
  donor_faces:
    type: face.instance
    foreach: expression
    in: {model: donor_model.model, expression: expressions.expressions}
    params: {identity: "${identity}"}
  donor_registered:
    type: mesh.register
    in: {source: neutral.mesh, target: donor_neutral.mesh, source_model: model.model, target_model: donor_model.model}
  expression_faces:
    type: transfer.expression
    foreach: target_expression
    in: {reference: neutral.mesh, target_neutral: donor_neutral.mesh, target_expression: donor_faces.mesh,
         reference_model: model.model, target_model: donor_model.model, registered_neutral: donor_registered.registered}

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: model.model
  neutral: neutral.mesh
  faces: expression_faces.expression
  expressions: expressions.expressions
