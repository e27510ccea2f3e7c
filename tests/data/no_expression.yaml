# With no expression (T_e = T_n) every scheme must give the reference back
# where it is: S~_n and S~_e are one set of points, so every transform is
# the identity. The target is graphs/lib/target_${target}.yaml (procedural
# coarser or denser than the 60-row reference, MediaPipe, ICT); the truth is
# the reference neutral itself, so dt_expression_rms is how far S_e moved.
vars:
  target: procedural
  rows: 40
  graphs_lib: ../../graphs/lib
  ict_folder: !path ../../../shared/data/ict-facekit-face   # beside the project; the target files inherit both
  mediapipe_file: !path ../../../shared/data/mediapipe-canonical/canonical_face_model.obj
include:
  target:
    file: "${graphs_lib}/target_${target}.yaml"
    vars: {rows: "${rows}"}
nodes:
  reference_model: {type: face.procedural, params: {rows: 60}}
  reference: {type: face.instance, in: {model: reference_model.model}}
  registered:
    type: mesh.register
    in: {source: reference.mesh, target: target.neutral, source_model: reference_model.model, target_model: target.model}
  extended:
    type: transfer.expression
    in: &in
      reference: reference.mesh
      target_neutral: target.neutral
      target_expression: target.neutral
      reference_model: reference_model.model
      target_model: target.model
      registered_neutral: registered.registered
      truth: reference.mesh
    params: {scheme: extended}
  original:
    type: transfer.expression
    in: *in
    params: {scheme: original}
  nearest_centroid:
    type: transfer.expression
    in: *in
    params: {scheme: nearest_centroid}
outputs:
  extended: {from: extended.metrics, metrics_prefix: extended_}
  original: {from: original.metrics, metrics_prefix: original_}
  nearest: {from: nearest_centroid.metrics, metrics_prefix: nearest_centroid_}
  registration: {from: registered.metrics}
