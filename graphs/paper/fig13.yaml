# The paper's Fig. 13 (a) on a target: several plausible wrinkle sets for one
# expression of a face of another topology. The WEN's input for the target's
# brow raise (fitted as graphs/lib/wrinkle_target.yaml fits it) is drawn
# with noise (wen.sample: the first without), each map put on the
# reference's coarse expression and transferred to the target (Eq. 14), so
# the variants are the target's own wrinkles, not the reference's.
#
#   furrow run graphs/paper/fig13.yaml --out F13
#
# The learning vars are graphs/demo.yaml's: after `make demo` its models are
# reused and this takes about 23 s on 2 cores. F13/renders_target_variants.png: the variants on the target,
# colour-mapped (±0.3 mm); F13/renders_reference_variants.png: the same
# maps on the reference; F13/metrics.json: the variants' spread
# (variant_rms_NNN: each one's RMS difference from the first, cm, at the
# target's vertices; transfer_* as transfer.wrinkles reports).
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  age: 35
  target_rows: 64
  variants: 5
  sigma: 0.3                  # noise SD on the WEN's standardised input (learn.yaml's Fig. 13 on the reference: 0.3)

include:
  wrinkles:
    file: ../lib/wrinkle_target.yaml
    vars:
      keyframes: [browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]
      lambda: 0

nodes:
  frame: {type: seq.item, in: {frames: wrinkles.fitted}, params: {index: 0}}
  samples:
    type: wen.sample
    in: {vae: wrinkles.vae.model, wen: wrinkles.wen.model, frame: frame.item}
    params: {count: "${variants}", sigma: "${sigma}", seed: "${seed}", age: "${age}"}
  coarse: {type: seq.item, in: {frames: wrinkles.reference_coarse}, params: {index: 0}}
  on_reference: {type: tensor.to_mesh, foreach: map, in: {mesh: coarse.item, map: samples.maps}}
  reference_variants: {type: mesh.displace, foreach: mesh, in: {mesh: on_reference.mesh}}
  reference_coarse: {type: seq.repeat, in: {value: coarse.item, like: samples.maps}}
  target_face: {type: seq.item, in: {frames: wrinkles.subdivided.frames}, params: {index: 0}}
  target_frames: {type: seq.repeat, in: {value: target_face.item, like: samples.maps}}
  transfer:
    type: transfer.wrinkles
    in: {target_neutral: wrinkles.subdivided.mesh, target_frames: target_frames.frames, reference_neutral: wrinkles.reference_fitted_neutral,
         reference_coarse: reference_coarse.frames, reference_wrinkled: reference_variants.mesh,
         target_model: wrinkles.target_model, reference_model: wrinkles.reference_model}
    params: {lambda: 0}
  spread: {type: mesh.distance, foreach: mesh, in: {mesh: transfer.frames, truth: first_variant.item, rest: target_face.item}}
  first_variant: {type: seq.item, in: {frames: transfer.frames}, params: {index: 0}}
  spread_summary: {type: metrics.gather, in: {frames: spread.metrics}, params: {stats: [max], per_frame: true}}

outputs:
  renders_target_variants:
    {from: transfer.frames, picture: {frame_on: wrinkles.target_neutral, property: wrinkle, range: 0.03, width: 328, height: 410}}
  renders_reference_variants:
    {from: on_reference.mesh, picture: {frame_on: wrinkles.reference_neutral, property: displacement, range: 0.03, width: 328, height: 410}}
  spread: {from: spread_summary.metrics, metrics_prefix: variant_}
  transfer: {from: transfer.metrics, metrics_prefix: transfer_}
