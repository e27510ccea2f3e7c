# The paper's Fig. 17 as a measurement: the wrinkles transferred onto a
# procedural target of another topology and identity, against that target's
# own true wrinkles (it is a procedural face, so its truth is known), per
# face region and per expression (mesh.region_wrinkles): the kept depth and
# the RMS error in each region, and outside_ratio_NNN, the transferred
# displacement's RMS outside the regions that hold the truth's wrinkles over
# its RMS inside them (an offset over the whole face raises it), beside the
# truth's own (truth_outside_ratio_NNN). Each expression's own wrinkles are
# compared (its change from the neutral, the first frame): the procedural
# skin's static wrinkles reach every region and would hide what the
# expression puts where.
#
#   furrow run graphs/paper/fig17.yaml --out F17
#
# The learning vars are graphs/demo.yaml's: after `make demo` its models are
# reused and this takes about a minute on 2 cores (the transfers of four
# expressions onto a 64-row target); cold, the demo's learning first (about
# 6 minutes). F17/regions.csv: frame, region, kept, rms, truth_rms,
# result_rms, wrinkled; F17/metrics.json: kept_REGION, rms_REGION,
# outside_ratio_001..004, truth_outside_ratio_001..004, outside_ratio_max;
# F17/renders_target_wrinkled: the transferred wrinkles colour-mapped.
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
    in: {meshes: wrinkles.transfer.frames, truths: wrinkles.target.true_wrinkles.coarse,
         model: wrinkles.target.model, neutral: wrinkles.target.neutral}
    params: {subtract_first: true}

outputs:
  regions: {from: regions.table, file: regions.csv}
  region_metrics: {from: regions.metrics}
  renders_target_wrinkled: wrinkles.wrinkle_map_renders
