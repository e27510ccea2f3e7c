# The paper's Fig. 5: a reference face given a target's expressions by
# deformation transfer, the extended scheme (Eq. 11) against the original
# (Sumner & Popović's correspondence), on a target sparser than the
# reference (40 grid rows, about 1,500 vertices, against its 108 rows and
# 6,104) and one much denser (240 rows, 30,587 vertices: the paper's BFM
# case, where the original fails), each of another identity, six
# expressions each. The truth is the reference performing the same
# expression weights, so every transfer has an error to measure
# (dt_expression_relative: the RMS distance to the truth over the truth's
# RMS displacement). No learning: the procedural face model alone.
#
# Both schemes stand on one registration of the reference onto the target
# (S~_n): here its 68 landmarks weigh 0.3 of a closest point (mesh.register's
# default 10) and each stiffness takes 6 closest-point updates (default 3).
# Eq. 11 is only as good as that registration: with the defaults its error
# sits along the jaw and chin, and the extended scheme loses the dense
# target's smile and jawOpen (0.046 vs 0.045, 0.021 vs 0.019; mean 0.038 vs
# 0.044); with these it wins all six there (mean 0.032 vs 0.043) and on the
# sparse one (0.048 vs 0.129). Not the default: on ICT-FaceKit the same
# settings let its landmarks drift 1 cm (docs/results/method-and-results.md, Fig. 5).
# The second command is the defaults.
#
#   furrow run graphs/paper/fig05.yaml --out F5
#   furrow run graphs/paper/fig05.yaml --out F5_defaults --set registered.marker_weight=10 --set registered.iterations=3
#
# About 7 s on 2 cores (most of it the dense target's registration and
# transfers); --set target_rows=40
# gives both variants the sparse target (one computation, seconds). F5/metrics.json:
# extended_dt_expression_relative_NNN@target_rows=R (per expression) and
# _mean, the same for original_; F5/sweep.csv one row per target;
# F5/target_rows=R/renders_*: the reference's expressions, extended | original | truth.
vars:
  target_rows: 40
  expressions:
    - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
    - browDown_L=1+browDown_R=1
    - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
    - mouthSmile_L=1+mouthSmile_R=1
    - jawOpen=1
    - mouthPucker=1

nodes:
  reference_model: {type: face.procedural, params: {rows: 108}}
  reference_neutral: {type: face.instance, in: {model: reference_model.model}, params: {identity: [0.4, -0.3, 0.2]}}
  expressions: {type: face.expression_set, in: {model: reference_model.model}, params: {expressions: "${expressions}"}}
  truth:
    type: face.instance
    foreach: expression
    in: {model: reference_model.model, expression: expressions.expressions}
    params: {identity: [0.4, -0.3, 0.2]}
  target_model: {type: face.procedural, params: {rows: "${target_rows}"}}
  target_neutral: {type: face.instance, in: {model: target_model.model}, params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]}}
  target_faces:
    type: face.instance
    foreach: expression
    in: {model: target_model.model, expression: expressions.expressions}
    params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]}
  registered:
    type: mesh.register
    in: {source: reference_neutral.mesh, target: target_neutral.mesh, source_model: reference_model.model, target_model: target_model.model}
    params: {marker_weight: 0.3, iterations: 6}   # see above
  extended:
    type: transfer.expression
    foreach: [target_expression, truth]
    in: &dt_in
      {reference: reference_neutral.mesh, target_neutral: target_neutral.mesh, target_expression: target_faces.mesh,
       reference_model: reference_model.model, target_model: target_model.model, registered_neutral: registered.registered,
       truth: truth.mesh}
    params: {scheme: extended}
  original: {type: transfer.expression, foreach: [target_expression, truth], in: *dt_in, params: {scheme: original}}
  extended_summary: {type: metrics.gather, in: {frames: extended.metrics}, params: {stats: [mean, max], per_frame: true}}
  original_summary: {type: metrics.gather, in: {frames: original.metrics}, params: {stats: [mean, max], per_frame: true}}
  summaries: {type: metrics.merge, in: {extended_: extended_summary.metrics, original_: original_summary.metrics}}
  figure:
    type: metrics.select
    in: {metrics: summaries.metrics}
    params: {names: [extended_dt_expression_relative_mean, original_dt_expression_relative_mean,
                     extended_dt_expression_relative_max, original_dt_expression_relative_max]}

outputs:
  transfers: {from: summaries.metrics}
  figure: {from: figure.metrics}
  renders_reference_expressions_extended:
    {from: extended.expression, picture: {frame_on: reference_neutral.mesh, width: 320, height: 400}}
  renders_reference_expressions_original:
    {from: original.expression, picture: {frame_on: reference_neutral.mesh, width: 320, height: 400}}
  renders_reference_expressions_true: {from: truth.mesh, picture: {frame_on: reference_neutral.mesh, width: 320, height: 400}}

sweep:
  grid: {target_rows: [40, 240]}
