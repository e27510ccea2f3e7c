# "This mesh, these expressions", on the models `make demo` trained (the same
# learning vars as graphs/demo.yaml, so after it this takes seconds): a bare
# mesh file as the target, no landmarks given, the brow raise and the smile.
#
#   furrow run graphs/examples/mesh_target.yaml --out M --set target_mesh=scan.obj
#
# The default mesh is MediaPipe's canonical face from ../shared/data (see
# README: Data). Its landmarks are found with ICT-FaceKit's face as the
# reference where ict_folder holds it (landmark_reference: auto), else with
# the embedded procedural face, which on a real face is about 1 cm off (the
# run then stops, saying what to give). M/renders_target_landmarks.png shows
# them, M/target_landmarks.csv lists them (correct it and give it back with
# --set target_landmarks_file=M/target_landmarks.csv); M/maps_target_wrinkled.png
# has the wrinkles colour-mapped, M/renders_target_wrinkled.png shaded.
vars:
  subjects: 24              # graphs/demo.yaml's learning: its cached models are reused
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  target_mesh: !path ../../../shared/data/mediapipe-canonical/canonical_face_model.obj
  target_landmarks: []      # 68 vertex indices of the file in iBUG order, -1 where it has none (none: found)
  target_landmarks_file: !path ""   # the same list from a file, e.g. M/target_landmarks.csv, corrected
  target_landmarks_loose: fail   # none given and the reference fits loosely: fail, or warn and take them
  target_units: auto        # the mesh's unit if known (mm, cm, m, in, ft): checked against its size
  landmark_reference: auto  # ict where ict_folder has it, else donor (the procedural face); or name one
  ict_folder: !path ../../../shared/data/ict-facekit-face
  # What the predicted wrinkles are for (as graphs/transfer.yaml's).
  age: 35
  own_identity: false
  wrinkle_gain: {}
  strict: false
  keyframes:
    - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
    - mouthSmile_L=1+mouthSmile_R=1
include:
  wrinkles:
    file: ../lib/wrinkle_target.yaml
    vars: {target: mesh, keyframes: "${keyframes}", lambda: 0, target_rows: 64}
outputs:
  renders_target_wrinkled: {from: wrinkles.wrinkled_renders, picture: true}
  maps_target_wrinkled: {from: wrinkles.wrinkle_map_renders, picture: true}
  renders_target_landmarks: wrinkles.target_landmark_render
  target_landmarks: {from: wrinkles.target_landmarks.landmarks, file: target_landmarks.csv}
  target_landmark_residuals: {from: wrinkles.target_landmarks.residual, file: target_landmark_residuals.csv}
  target_wrinkled: wrinkles.whole             # with the mesh's other pieces (eyeballs, teeth), if any
  transfer: {from: wrinkles.transfer.metrics}
