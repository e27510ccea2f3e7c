# The paper's Fig. 9: Eq. 14 against Eq. 15 on an animation whose target is
# registered anew every frame, as the paper does (and as a tracker's frames
# err): the target's points on the reference slide by a smooth random field
# of `registration_jitter` RMS (cm), another each frame, the same for both
# equations. Eq. 14 solves each frame alone and flickers; Eq. 15's temporal
# term holds each frame's wrinkles toward the last. graphs/animate.yaml with
# the jitter on; with it off (one registration for all frames, Furrow's
# default) the two are almost the same.
#
# lambda is 1 here, not the paper's 0.2: Eq. 15 solved frame after frame is a
# first-order filter, a = lambda / (1 + lambda), and it divides white
# frame-to-frame noise by (1 - a) / sqrt(1 + a): 0.77 at 0.2 (a flicker
# damped, still visible), 0.41 at 1. Measured at these vars: jitter_ratio
# 0.44 at lambda 1, 0.78 at 0.2 (the paper's, second command).
#
#   furrow run graphs/paper/fig09.yaml --out F9
#   furrow run graphs/paper/fig09.yaml --out F9_paper --set lambda=0.2
#
# The learning vars are graphs/demo.yaml's: after `make demo` its models are
# reused and this takes about 56 s on 2 cores. F9/metrics.json: temporal_jitter_eq14, temporal_jitter_eq15 (mean
# RMS frame-to-frame change of the wrinkle displacement, cm) and
# jitter_ratio (Eq. 15 over Eq. 14); F9/video.avi: coarse | Eq. 14 | Eq. 15;
# F9/two_frames.png: two consecutive frames of it side by side;
# F9/flicker.png and F9/flicker.avi: each frame's change from the one
# before, Eq. 14 | Eq. 15, colour-mapped at ±0.05 mm (the flicker seen).
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  lambda: 1                   # Eq. 15's temporal weight (see above; the paper's 0.2)
  registration_jitter: 0.05   # cm RMS: half a millimetre, a good tracker's frame-to-frame error
  transition: 6
  hold: 3
  fps: 15
  target_rows: 70             # the procedural target (graphs/animate.yaml's)
  render_width: 328           # each of the video's three panels
  render_height: 410

include:
  animation:
    file: ../animate.yaml
    vars: {registration_jitter: "${registration_jitter}", lambda: "${lambda}"}

nodes:
  consecutive: {type: seq.slice, in: {frames: animation.frames}, params: {start: 4, stop: 6}}
  # The flicker made visible: each frame's change of the wrinkle
  # displacement from the frame before, Eq. 14 | Eq. 15, at ±0.05 mm (at the
  # maps' ±0.3 mm the skin's texture hides a 0.02 mm flicker).
  eq14_change: {type: mesh.frame_change, in: {frames: animation.eq14.frames}}
  eq15_change: {type: mesh.frame_change, in: {frames: animation.transfer.frames}}
  eq14_change_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: eq14_change.frames, frame_on: animation.target_neutral}
    params: {property: change, range: 0.005, width: "${render_width}", height: "${render_height}"}
  eq15_change_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: eq15_change.frames, frame_on: animation.target_neutral}
    params: {property: change, range: 0.005, width: "${render_width}", height: "${render_height}"}
  change_frames: {type: image.pair, foreach: [left, right], in: {left: eq14_change_renders.image, right: eq15_change_renders.image}}
  flicker_video: {type: video.encode, in: {images: change_frames.image}, params: {fps: "${fps}"}}
  flicker_frame: {type: seq.item, in: {frames: change_frames.image}, params: {index: 5}}
  ratio:
    type: metrics.ratio
    in: {metrics: animation.jitter}
    params: {name: jitter_ratio, numerator: temporal_jitter_eq15, denominator: temporal_jitter_eq14}

outputs:
  jitter: {from: animation.jitter}
  ratio: {from: ratio.metrics}
  video: animation.video
  two_frames: {from: consecutive.frames, picture: true}
  flicker: {from: flicker_frame.item, file: flicker.png}   # frame 5's change from frame 4: Eq. 14 | Eq. 15
  flicker_video: {from: flicker_video.video, file: flicker.avi}
  eq14_change: {from: eq14_change.metrics, metrics_prefix: eq14_}   # eq14_change_rms: temporal_jitter_eq14 again, from the frames
  eq15_change: {from: eq15_change.metrics, metrics_prefix: eq15_}
