# An expression animation onto a face of another topology (paper 6.3,
# Fig. 9): every frame through graphs/lib/wrinkle_target.yaml with one
# subdivision decision for the whole sequence (the union over frames, so
# every frame has the same topology) and the temporally consistent transfer
# (Eq. 15, lambda 0.2); the same frames with Eq. 14 beside it for the
# comparison (the include's eq14); per-frame renders and a video (coarse | Eq. 14 | Eq. 15, the wrinkles colour-mapped).
#
#   furrow run graphs/animate.yaml --out A
#   furrow run graphs/animate.yaml --out A --set lambda=0.5 transition=12
#   furrow run graphs/animate.yaml --out A --set performance=take.csv --set performance_seconds=2
#   furrow run graphs/animate.yaml --out A --set target=mesh --set target_mesh=face.glb --set performance=face.glb
#
# A/metrics.json: temporal_jitter_eq14, temporal_jitter_eq15 (mean RMS
# frame-to-frame change of the wrinkle displacement, cm), subdivided_faces;
# A/video.avi; A/frames/ (one PNG per frame); A/target_wrinkled/ (one OBJ per
# frame) and A/target_wrinkled.glb (them as one animated glTF);
# A/wrinkle_maps/ (displacement/*.exr and normal/*.png per key expression,
# weights.csv per frame; metrics wrinkle_maps_relative, how closely they
# reproduce the frames).
vars:
  face: procedural
  ict_folder: !path ../../shared/data/ict-facekit-face   # beside the project
  # The learning: graphs/demo.yaml's (the same vars: after `make demo` its
  # models are reused, and this takes seconds to a few minutes).
  subjects: 24              # many people, a few seconds each; the last 4 held out of the learning
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  loss: edge
  vae_epochs: 10
  vae_ranks: 1              # processes that train the VAE together (docs/cluster.md, Training on several processes)
  wen_ranks: 1
  wen_epochs: 1000
  seed: 1
  target: procedural        # procedural | ict | mediapipe | head | mesh (target_mesh, target_landmarks, target_units)
  target_file: !path "lib/target_${target}.yaml"   # or a target graph of your own, with lib/target_mesh.yaml's vars and outputs
  target_mesh: !path ""     # target=mesh: your face (OBJ, PLY, or glTF/GLB: its morph targets perform the animation)
  target_landmarks: []      # target=mesh: 68 vertex indices of that file in iBUG order, -1 where it has none (none: found)
  target_landmarks_file: !path ""   # target=mesh: the same list from a file, e.g. the target_landmarks.csv a run wrote, corrected
  target_landmarks_loose: fail   # target=mesh, none given, a real face: landmarks found are rough (warn: take them)
  landmark_reference: auto  # target=mesh: the face its landmarks are found with: auto (ict where ict_folder has it, else donor) | donor (procedural) | ict
  target_units: auto        # the target's unit if known (mm, cm, m, in, ft): checked against its size
  mediapipe_file: !path ../../shared/data/mediapipe-canonical/canonical_face_model.obj
  target_rows: 70
  # What the predicted wrinkles are for: the age (years), the WEN's identity
  # (false: the reference's, the paper; true: the target's own shape), and a
  # gain per face region, e.g. --set 'wrinkle_gain={forehead: 1.5, nasolabial_L: 0}'.
  age: 35
  own_identity: false
  wrinkle_gain: {}
  strict: false             # an input outside what the WEN learned: an error rather than a warning
  # A captured performance instead of the keyframes: an ARKit CSV in the
  # Live Link Face layout (--set performance=take.csv) or a glTF/GLB clip of
  # morph weights (--set performance=face.glb: a rigged face's own clip), a
  # CSV's timecode rate, a glTF's clip by name ('': the first), and how much
  # of it to play (0: all; each frame is a whole transfer).
  performance: !path ""
  performance_timecode_fps: 60
  performance_clip: ""
  performance_seconds: 0
  # target=mesh, a glTF face with morph targets of its own: perform with them
  # (own), borrow the donor's by Eq. 11 (borrowed), or own where the
  # animation moves any of them (auto).
  target_expressions: auto
  lambda: 0.2               # Eq. 15's temporal weight (the paper's); 0: Eq. 14 in both columns
  registration_jitter: 0    # a registration per frame (cm RMS; graphs/paper/fig09.yaml): what makes Eq. 14 flicker
  transition: 6             # eased frames between keyframes
  hold: 3                   # frames each keyframe is held
  fps: 15
  wrinkle_map_size: 512     # the animated wrinkle maps' size (A/wrinkle_maps/)
  wrinkle_map_keys: 6       # their key expressions, at most
  render_width: 328         # each of the video's three panels
  render_height: 410

include:
  wrinkles:
    file: lib/wrinkle_target.yaml
    vars:
      keyframes:
        - neutral
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browInnerUp_L=0.3+browInnerUp_R=0.3
        - browDown_L=1+browDown_R=1+eyeSquint_L=0.5+eyeSquint_R=0.5
        - mouthSmile_L=1+mouthSmile_R=1+cheekSquint_L=0.6+cheekSquint_R=0.6
        - neutral

nodes:
  frame_images:
    type: image.pair
    foreach: [left, right, third]
    in: {left: wrinkles.coarse_renders, right: wrinkles.eq14_map_renders, third: wrinkles.wrinkle_map_renders}
  video: {type: video.encode, in: {images: frame_images.image}, params: {fps: "${fps}"}}
  # The wrinkled animation as one GLB (the first frame the mesh, each later
  # frame a morph target, a clip at the frames' times): what an engine or a
  # DCC tool imports; the run page's viewer plays it.
  glb: {type: mesh.export_gltf, in: {frames: wrinkles.whole}, params: {fps: "${fps}", name: "${target}"}}
  # The same wrinkles as engines apply them: a few key expressions' maps in
  # the target's UV layout (displacement EXR, tangent-space normals as 16-bit
  # PNG) and per-frame blend weights; metrics say how closely they reproduce
  # every frame at the vertices.
  wrinkle_maps:
    type: map.animated_wrinkles
    in: {frames: wrinkles.transfer.frames}
    params: {size: "${wrinkle_map_size}", keys: "${wrinkle_map_keys}", fps: "${fps}"}
  transfers: {type: metrics.merge, in: {eq15_: wrinkles.transfer.metrics, eq14_: wrinkles.eq14.metrics}}
  jitter:
    type: metrics.select
    in: {metrics: transfers.metrics}
    params: {names: [eq14_temporal_jitter=temporal_jitter_eq14, eq15_temporal_jitter=temporal_jitter_eq15]}

outputs:
  subdivision: {from: wrinkles.subdivided.metrics}
  jitter: {from: jitter.metrics}
  transfers: {from: transfers.metrics}
  frames: frame_images.image
  video: video.video
  target_wrinkled: wrinkles.whole             # with the mesh's other pieces (eyeballs, teeth), if any
  target_wrinkled_glb: {from: glb.glb, file: target_wrinkled.glb}   # the same frames as one animated GLB
  glb: {from: glb.metrics}
  wrinkle_map_displacement: {from: wrinkle_maps.displacement, file: wrinkle_maps/displacement.exr}   # one per key
  wrinkle_map_normals: {from: wrinkle_maps.normals, file: wrinkle_maps/normal.png16}                 # 16-bit PNG
  wrinkle_map_weights: {from: wrinkle_maps.weights, file: wrinkle_maps/weights.csv}                  # per frame
  # For graphs over this one (paper/fig09.yaml): Eq. 14's and Eq. 15's frames, and the target at rest.
  eq14: {from: wrinkles.eq14, export: false}
  transfer: {from: wrinkles.transfer, export: false}
  target_neutral: {from: wrinkles.target_neutral, export: false}
  wrinkle_maps: {from: wrinkle_maps.metrics}
  training_vae: {from: wrinkles.vae.history, file: training/vae}   # loss per epoch: the run page's curves
  training_wen: {from: wrinkles.wen.history, file: training/wen}
  target_landmarks: {from: wrinkles.target_landmarks.landmarks, file: target_landmarks.csv}   # 68 vertex indices (-1: none)
  target_landmark_residuals: {from: wrinkles.target_landmarks.residual, file: target_landmark_residuals.csv}
  renders_target_landmarks: wrinkles.target_landmark_render   # blue given, red found
