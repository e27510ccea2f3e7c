# A face known only as a mesh, made a target for lib/wrinkle_target.yaml:
# its landmarks completed (or found, with none given), and the procedural
# face's expressions given to it. Included by lib/target_mesh.yaml (a mesh
# file) and lib/target_head.yaml (a whole head), which feed it the mesh:
#
#   include:
#     borrowed:
#       file: borrowed_expressions.yaml
#       in: {given.mesh: M, donor_registered.source: M, expression_faces.reference: M}
#
# `target_landmarks`: 68 vertex indices of the file in iBUG order, -1 where
# the mesh has no such point (given.source_vertex maps them where loading
# dropped vertices). face.complete_landmarks finds the rest: from 5 or more
# given by registering the donor, which has all 68; from fewer (none at all)
# by finding the face without markers first. Each keyframe of the donor (a
# procedural face of `rows` rows and `identity`) is given to the mesh by
# deformation transfer (Eq. 11); transfer.expression stops a result that is
# not plausible, naming the frame.
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  performance: !path ""          # from the including graph: an ARKit CSV played instead of the keyframes
  performance_timecode_fps: 60
  performance_clip: ""
  performance_seconds: 0
  transition: 0
  hold: 1
  fps: 30
  target_landmarks: []      # from the including graph
  target_landmarks_file: !path ""   # or the list from a file (CSV, text or .npy): e.g. X/target_landmarks.csv, corrected
  target_name: mesh
  target_units: auto        # the mesh's unit if known (mm, cm, m, in, ft): checked against its size
  target_landmarks_loose: fail   # none given and the reference fits loosely (a real face): fail, or warn and go on
  landmark_reference: donor # the face the landmarks are found with: donor (procedural) | ict (a real face, for real meshes) | auto (ict where ict_folder has it)
include:
  landmark_reference: {file: "landmark_reference_${landmark_reference}.yaml"}
nodes:
  given:
    type: face.from_mesh
    params: {name: "${target_name}", landmarks: "${target_landmarks}", landmarks_file: "${target_landmarks_file}"}
  donor_model: {type: face.procedural, params: {rows: "${rows}"}}
  model:
    type: face.complete_landmarks
    in: {model: given.model, reference: landmark_reference.model}
    params: {loose_fit: "${target_landmarks_loose}"}
  donor_neutral:
    type: face.instance
    in: {model: donor_model.model}
    params: {identity: "${identity}"}
  expressions:
    type: face.expression_animation
    in: {model: donor_model.model}
    params: {keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}",
             performance: "${performance}", timecode_fps: "${performance_timecode_fps}", clip: "${performance_clip}",
             seconds: "${performance_seconds}"}
  donor_faces:
    type: face.instance
    foreach: expression
    in: {model: donor_model.model, expression: expressions.expressions}
    params: {identity: "${identity}"}
  donor_registered:
    type: mesh.register
    in: {target: donor_neutral.mesh, source_model: model.model, target_model: donor_model.model}
    params: {source_units: "${target_units}", target_units: cm}   # the procedural donor is in cm
  expression_faces:
    type: transfer.expression
    foreach: target_expression
    in: {target_neutral: donor_neutral.mesh, target_expression: donor_faces.mesh,
         reference_model: model.model, target_model: donor_model.model, registered_neutral: donor_registered.registered}
  # Where the landmarks are: given (blue) and found (red) marked on the mesh.
  facing: {type: face.facing, in: {model: model.model}}   # so a mesh written z-up is pictured from its face's front
  landmark_render: {type: render.mesh, in: {mesh: model.marked, facing: facing.facing}, params: {property: landmark, range: 1}}

outputs:
  model: model.model
  faces: expression_faces.expression
  expression_metrics: expression_faces.metrics   # per frame: Eq. 11's check (dt_flipped, dt_max_motion, ...)
  expressions: expressions.expressions
  landmarks: model                    # .landmarks, .residual, .marked, .metrics
  landmark_reference: landmark_reference.model   # the face they are found with
  landmark_render: landmark_render.image
  donor_registration: donor_registered.metrics   # the donor registered onto the face (marker and surface RMS)
