# The face lib/borrowed_expressions.yaml finds a mesh's landmarks with, for
# real faces (landmark_reference: ict): ICT-FaceKit's mean face with its 68
# landmarks, from ict_folder (see README: Data). On MediaPipe's canonical face
# it finds MediaPipe's 18 numbered points 0.11 cm off on average without any
# given, where the procedural donor is 1 cm off.
vars:
  ict_folder: !path ""   # from the including graph
nodes:
  model: {type: face.ict, params: {folder: "${ict_folder}", identities: 0}}
outputs:
  model: model.model
