# Wrinkles for a face of another topology (paper section 6), from the models
# `make demo` trains (graphs/demo.yaml's learning vars: its cached results
# are reused). Your own face mesh:
#
#   furrow run graphs/transfer.yaml --out X --set target=mesh --set target_mesh=face.obj
#
# The
# pipeline is graphs/lib/wrinkle_target.yaml: each target expression given
# to the reference (Eq. 11), fitted (Eq. 12-13), its wrinkle map predicted
# (WEN -> decoder) on the reference (S^_e -> S^_{e+w}); a first transfer says
# where the target needs subdivision, and the wrinkles go onto the
# subdivided target (Eq. 14).
#
#   furrow run graphs/transfer.yaml --out X
#   furrow run graphs/transfer.yaml --out X --set target=ict     # ICT-FaceKit (quads, 9,409 vertices)
#   furrow run graphs/transfer.yaml --out X --set wrinkles/subdivided.epsilon=0.005   # less subdivision
#
# The default target is a procedural face of another resolution (70 rows
# against the reference's 108) and identity.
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
  target_mesh: !path ""     # target=mesh: your face (OBJ or PLY)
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

include:
  wrinkles:
    file: lib/wrinkle_target.yaml
    vars:
      keyframes:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
      lambda: 0             # separate expressions, not an animation: Eq. 14

outputs:
  registration: {from: wrinkles.registered_neutral.metrics}
  subdivision: {from: wrinkles.subdivided.metrics}
  coarse_transfer: {from: wrinkles.coarse_transfer.metrics, metrics_prefix: coarse_transfer_}
  transfer: {from: wrinkles.transfer.metrics, metrics_prefix: transfer_}
  target_wrinkled: wrinkles.whole             # with the mesh's other pieces (eyeballs, teeth), if any
  target_coarse: wrinkles.subdivided.frames
  predicted_maps: wrinkles.maps
  renders_target_coarse: {from: wrinkles.coarse_renders, picture: true}
  renders_target_wrinkled: {from: wrinkles.wrinkled_renders, picture: true}
  renders_reference_wrinkled: {from: wrinkles.reference_renders, picture: true}
  maps_target_wrinkled: {from: wrinkles.wrinkle_map_renders, picture: true}        # the wrinkle displacement colour-mapped, ±0.3 mm
  maps_reference_wrinkled: {from: wrinkles.reference_map_renders, picture: true}
  target_landmarks: {from: wrinkles.target_landmarks.landmarks, file: target_landmarks.csv}   # 68 vertex indices (-1: none)
  target_landmark_residuals: {from: wrinkles.target_landmarks.residual, file: target_landmark_residuals.csv}
  renders_target_landmarks: wrinkles.target_landmark_render   # blue given, red found
