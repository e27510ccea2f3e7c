# transfer.wrinkles on four frames of a growing brow raise: the procedural
# reference (60 rows) carries its ground-truth wrinkles; the target is
# another identity at 90 rows (vars change both). Used by test_cli.
vars:
  lambda: 0.2
  reference_rows: 60
  target_rows: 90
nodes:
  ref: {type: face.procedural, params: {rows: "${reference_rows}"}}
  tgt: {type: face.procedural, params: {rows: "${target_rows}"}}
  exprs:
    type: face.expression_set
    in: {model: ref.model}
    params:
      expressions: [browInnerUp_L=0.5+browInnerUp_R=0.5, browInnerUp_L=0.6+browInnerUp_R=0.6, browInnerUp_L=0.7+browInnerUp_R=0.7, browInnerUp_L=0.8+browInnerUp_R=0.8]
  ref_n: {type: face.instance, in: {model: ref.model}}
  tgt_n:
    type: face.instance
    in: {model: tgt.model}
    params: {identity: [0.8, -0.5, 0.3, 0.6]}
  # Without the static fine detail: it covers the whole face (0.04 mm RMS at
  # rest, as real skin's), and these tests follow where the brow raise's
  # furrows go (subdivided_transfer.yaml: only their region is refined).
  ref_wr:
    type: face.wrinkles
    foreach: expression
    in: {model: ref.model, expression: exprs.expressions}
    params: {fine_detail: 0}
  tgt_e:
    type: face.instance
    foreach: expression
    in: {model: tgt.model, expression: exprs.expressions}
    params: {identity: [0.8, -0.5, 0.3, 0.6]}
  wt:
    type: transfer.wrinkles
    in: {target_neutral: tgt_n.mesh, target_frames: tgt_e.mesh, reference_neutral: ref_n.mesh,
         reference_coarse: ref_wr.coarse, reference_wrinkled: ref_wr.detailed, target_model: tgt.model, reference_model: ref.model}
    params: {lambda: "${lambda}"}
outputs:
  metrics: {from: wt.metrics}
  wrinkled: wt.frames
  # The nodes, for graphs over this one (subdivided_transfer.yaml, tests/test_cli.cpp): base.tgt_n.mesh
  ref: {from: ref, export: false}
  tgt: {from: tgt, export: false}
  ref_n: {from: ref_n, export: false}
  tgt_n: {from: tgt_n, export: false}
  tgt_e: {from: tgt_e, export: false}
  ref_wr: {from: ref_wr, export: false}
  wt: {from: wt, export: false}
