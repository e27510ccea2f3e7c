# The paper's two-pass wrinkle transfer (6.3): a first transfer onto the
# coarse target decides where to subdivide (union over frames), then the
# wrinkles go onto the subdivided target, here one much coarser than the
# reference (24 rows against 60), the case subdivision is for (Fig. 7).
# Includes wrinkle_transfer.yaml (copied next to this file by test_cli).
include:
  base: {file: wrinkle_transfer.yaml, vars: {lambda: 0, target_rows: 24}}
nodes:
  sub:
    type: mesh.subdivide
    in: {mesh: base.tgt_n.mesh, frames: base.tgt_e.mesh, decide_by: base.wt.frames}
    params: {property: wrinkle, epsilon: 0.003, rule: max, levels: 2}
  fine:
    type: transfer.wrinkles
    in: {target_neutral: sub.mesh, target_frames: sub.frames, reference_neutral: base.ref_n.mesh,
         reference_coarse: base.ref_wr.coarse, reference_wrinkled: base.ref_wr.detailed,
         target_model: base.tgt.model, reference_model: base.ref.model}
    params: {lambda: 0}
outputs:
  coarse: {from: base.wt.metrics, metrics_prefix: coarse_}
  subdivision: {from: sub.metrics}
  fine: {from: fine.metrics, metrics_prefix: fine_}
  fine_frames: fine.frames
