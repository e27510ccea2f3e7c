# The paper's Fig. 17 as a measurement: the wrinkles transferred onto a
# procedural target of another topology and identity, against that target's
# own true wrinkles (it is a procedural face, so its truth is known), per
# face region and per expression (mesh.region_wrinkles): the kept depth and
# the RMS error in each region. Each expression's own wrinkles are compared
# (its change from the neutral, the first frame): the procedural skin's
# static wrinkles reach every region and would hide what the expression
# puts where.
#
# And whether the transfer puts anything where the reference has no
# wrinkles: inside and outside are decided vertex by vertex by the
# reference's own wrinkles at each target vertex (transfer.wrinkles'
# reference_wrinkle); outside_ratio_NNN is the transferred displacement's
# RMS outside over its RMS inside, outside_offset_ratio_NNN the same of its
# part broader than 1 cm (an offset over the face), each beside the
# reference's own (inside_from_...) and the truth's (truth_outside_ratio_NNN).
#
#   furrow run graphs/paper/fig17.yaml --out F17
#   furrow run graphs/paper/fig17.yaml --out F17_paper --set wrinkles/transfer.reference_low_frequencies=0
#   furrow run graphs/paper/fig17.yaml --out F17_wen --set wrinkles/static_skin.strain_to=0
#
# The second is the paper's Eq. 14 alone: its least squares leave a broad
# offset (the smile's outside_offset_ratio 0.16 against the reference's
# 0.029; the squint's 0.053 against 0.013); the first keeps the reference's
# own low frequencies (0.025, 0.014). The third is the WEN's maps as they
# are: they change the fine texture everywhere with the expression
# (outside_ratio 0.081, 0.078, 0.116, 0.123; with the default static skin,
# map.static_skin, 0.062, 0.043, 0.066, 0.055). About 24 s on 2 cores after `make demo`
# (its learning vars: the models are reused); cold, the demo's learning first
# (about 6 minutes). F17/regions.csv: frame, region, kept, rms, truth_rms,
# result_rms, wrinkled; F17/metrics.json: kept_REGION, rms_REGION,
# outside_ratio_001..004, outside_offset_ratio_001..004, their
# inside_from_ (the reference's) and truth_ counterparts, outside_ratio_max;
# F17/renders_target_wrinkled: the transferred wrinkles colour-mapped;
# F17/change.png: each expression's change from the neutral (brow raise,
# frown; squint, smile), the reference's | the target's, at ±0.15 mm.
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  loss: edge
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  age: 35
  target_rows: 64

include:
  wrinkles:
    file: ../lib/wrinkle_target.yaml
    vars:
      keyframes:
        - neutral             # first: the static wrinkles, subtracted from each expression's
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
      lambda: 0               # separate expressions: Eq. 14

nodes:
  regions:
    type: mesh.region_wrinkles
    in: {meshes: wrinkles.transfer.frames, truths: wrinkles.target_true_wrinkles.coarse,
         model: wrinkles.target_model, neutral: wrinkles.target_neutral}
    params: {subtract_first: true, inside_from: reference_wrinkle}

  # How much of each map is the neutral's (map.static_skin): all of the
  # neutral first frame's, the skin around each expression's wrinkles.
  static_skin: {type: metrics.gather, in: {frames: wrinkles.static_skin.metrics}, params: {stats: [mean], per_frame: true}}
  # Each expression's change from the neutral, on the reference (its
  # predicted map) and on the target (what the transfer brings), at ±0.15 mm:
  # does anything change where the face does not move?
  reference_change:
    {type: mesh.frame_change, in: {frames: wrinkles.gained_reference_maps}, params: {property: displacement, from: first}}
  facing: {type: face.facing, in: {model: wrinkles.target_model}}
  target_change: {type: mesh.frame_change, in: {frames: wrinkles.transfer.frames}, params: {from: first}}
  reference_change_renders:
    {type: render.mesh, foreach: mesh, in: {mesh: reference_change.frames, frame_on: wrinkles.reference_neutral},
     params: {property: change, range: 0.015, width: 410, height: 512}}
  target_change_renders:
    {type: render.mesh, foreach: mesh, in: {mesh: target_change.frames, frame_on: wrinkles.target_neutral, facing: facing.facing},
     params: {property: change, range: 0.015, width: 410, height: 512}}
  change_pairs: {type: image.pair, foreach: [left, right], in: {left: reference_change_renders.image, right: target_change_renders.image}}
  expression_pairs: {type: seq.slice, in: {frames: change_pairs.image}, params: {start: 1}}

outputs:
  change: {from: expression_pairs.frames, picture: {columns: 2, gap: 12}, file: change.png}
  regions: {from: regions.table, file: regions.csv}
  region_metrics: {from: regions.metrics}
  static_skin: {from: static_skin.metrics}
  renders_target_wrinkled: wrinkles.wrinkle_map_renders
