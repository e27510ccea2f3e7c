# A target face for graphs/lib/wrinkle_target.yaml from a bare mesh file
# (OBJ or PLY, any face: a scan, another tool's model), the route for "this
# mesh, these expressions":
#
#   furrow run graphs/transfer.yaml --out X --set target=mesh \
#     --set target_mesh=scan.obj --set 'target_landmarks=[...]'
#
# The mesh is cleaned on load (windings made consistent and outward, stray
# vertices dropped), made a face model by face.from_mesh with
# `target_landmarks`: 68 vertex indices of the file in iBUG order, -1 where
# the mesh has no such point, at least 4 given (the brows, eye and mouth
# corners, nose tip and chin are the useful ones). It has no expression
# shapes of its own, so it borrows the procedural face's: each keyframe is
# given to it by deformation transfer (Eq. 11) from a procedural donor of
# `rows` rows and `identity`; transfer.expression stops a result that is not
# plausible (a whole head, another unit), naming the frame.
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
  target_mesh: !path ""     # from the including graph
  target_landmarks: []      # from the including graph
  target_name: mesh
nodes:
  neutral: {type: mesh.load, params: {file: "${target_mesh}"}}
  model:
    type: face.from_mesh
    in: {mesh: neutral.mesh, source_vertex: neutral.source_vertex}   # landmarks are the file's indices
    params: {name: "${target_name}", landmarks: "${target_landmarks}"}
  donor_model: {type: face.procedural, params: {rows: "${rows}"}}
  donor_neutral:
    type: face.instance
    in: {model: donor_model.model}
    params: {identity: "${identity}"}
  expressions:
    type: face.expression_animation
    in: {model: donor_model.model}
    params: {keyframes: "${keyframes}", transition: "${transition}", hold: "${hold}", fps: "${fps}"}
  donor_faces:
    type: face.instance
    foreach: expression
    in: {model: donor_model.model, expression: expressions.expressions}
    params: {identity: "${identity}"}
  donor_registered:
    type: mesh.register
    in: {source: neutral.mesh, target: donor_neutral.mesh, source_model: model.model, target_model: donor_model.model}
  expression_faces:
    type: transfer.expression
    foreach: target_expression
    in: {reference: neutral.mesh, target_neutral: donor_neutral.mesh, target_expression: donor_faces.mesh,
         reference_model: model.model, target_model: donor_model.model, registered_neutral: donor_registered.registered}

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: model.model
  neutral: neutral.mesh
  faces: expression_faces.expression
  expressions: expressions.expressions
