# The face lib/borrowed_expressions.yaml finds a mesh's landmarks with where
# the user did not choose (landmark_reference: auto, the transfer graphs'
# default for target=mesh): ICT-FaceKit's mean face where ict_folder holds it
# (a real face: MediaPipe's 18 numbered points 0.11 cm off), else the
# procedural donor (embedded, so the route runs on any machine; on real faces
# about 1 cm off, and face.complete_landmarks stops saying so).
vars:
  rows: 108
  ict_folder: !path ""   # from the including graph
nodes:
  model: {type: face.landmark_reference, params: {ict_folder: "${ict_folder}", rows: "${rows}"}}
outputs:
  model: model.model
