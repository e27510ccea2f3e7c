# A target face for graphs/lib/wrinkle_target.yaml: the procedural face at
# another resolution (rows) and identity, performing `keyframes` (held
# `hold` frames, `transition` eased frames between; transition 0, hold 1:
# one frame per keyframe). Nodes the pipeline uses: model, neutral, faces,
# expressions.
vars:
  rows: 70
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
  ict_folder: ""
nodes:
  model: {type: face.procedural, params: {rows: "${rows}"}}
  neutral:
    type: face.instance
    in: {model: model.model}
    params: {identity: "${identity}"}
  expressions:
    type: face.expression_animation
    in: {model: model.model}
    params: {keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}"}
  faces:
    type: face.instance
    foreach: expression
    in: {model: model.model, expression: expressions.expressions}
    params: {identity: "${identity}"}
