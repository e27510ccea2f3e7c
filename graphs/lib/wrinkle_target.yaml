# The paper's section 6 on one target (a face of another topology with its
# expressions or an animation), from the models lib/learn.yaml trains:
#   6.1  the target's neutral registered onto the reference once; each
#        target expression given to the reference (Eq. 11, transfer.expression)
#   6.2  identity and expression vectors fitted (Eq. 12-13), the wrinkle map
#        predicted (WEN -> decoder), S^_e and S^_{e+w} built
#   6.3  a first transfer onto the coarse target says where the wrinkles are;
#        the target and all its frames are subdivided there (one decision,
#        the union over frames: one topology); the wrinkles go onto the
#        subdivided target (Eq. 14, or Eq. 15 with lambda > 0).
# Included by graphs/transfer.yaml, graphs/animate.yaml and graphs/demo.yaml.
# The target comes from lib/target_${target}.yaml.
vars:
  face: procedural
  ict_folder: ../../../shared/data/ict-facekit-face   # relative to graphs/lib
  subjects: 6
  seconds: 48
  model_subjects: 40
  map_size: 128
  loss: edge
  vae_epochs: 12
  wen_epochs: 1000
  seed: 1
  target: procedural            # procedural | ict | mediapipe (lib/target_*.yaml)
  mediapipe_file: ../../../shared/data/mediapipe-canonical/canonical_face_model.obj   # relative to graphs/lib
  target_rows: 70               # procedural target's grid rows (the reference has 108)
  keyframes: [browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]
  transition: 0                 # frames eased between keyframes (0: one frame per keyframe)
  hold: 1
  fps: 30
  # Eq. 15's temporal weight: transfer.wrinkles' own default (the paper's
  # 0.2), for animations; graphs of separate expressions set 0 (Eq. 14),
  # since Eq. 15 would blend unrelated frames. Subdivision (epsilon, rule,
  # levels) takes mesh.subdivide's defaults; --set wrinkles/subdivided.epsilon=...
  lambda: 0.2
  reference_subject: 0          # the captured subject (row of learn/data/captured_subjects) that is the reference
  render_width: 820             # the pictures (a video's frames can be smaller)
  render_height: 1024

include:
  learn:
    file: learn.yaml
  target:
    file: "target_${target}.yaml"
    vars:
      rows: "${target_rows}"

nodes:
  # --- 6.1: the reference with each target expression (Eq. 11) -----------
  # The reference S_n is one of the captured subjects: the WEN is asked for
  # the wrinkles of the face it deforms, and it knows a captured subject's
  # (measured on the demo, a full brow raise on the reference: 0.55 of the
  # true depth kept for a captured subject, 0.05 for the model's mean face,
  # whose wrinkles three subjects cannot teach).
  reference_identity:
    type: matrix.row
    in: {matrix: learn/data/captured_subjects.identities}
    params: {row: "${reference_subject}"}
  reference_neutral:
    type: face.instance
    in: {model: learn/data/source/model.model, identity: reference_identity.vector}
  registered_neutral:
    type: mesh.register
    in: {source: reference_neutral.mesh, target: target/neutral.mesh,
         source_model: learn/data/source/model.model, target_model: target/model.model}
  deformed:
    type: transfer.expression
    foreach: target_expression
    in: {reference: reference_neutral.mesh, target_neutral: target/neutral.mesh, target_expression: target/faces.frames,
         reference_model: learn/data/source/model.model, target_model: target/model.model,
         registered_neutral: registered_neutral.registered}

  # --- 6.2: fit (Eq. 12-13), predict the wrinkle map, build S^_e, S^_{e+w} --
  # One identity for the target (all its frames are one individual), then
  # each frame's expression for it.
  frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: deformed.expression}}
  target_identity:
    type: bilinear.fit_identity
    in: {bilinear: learn/data/bilinear.bilinear, frames: frames.frame}
  fitted:
    type: bilinear.fit
    foreach: frame
    in: {bilinear: learn/data/bilinear.bilinear, frame: target_identity.frames}
  maps:
    type: wen.predict
    foreach: frame
    in: {vae: learn/vae.model, wen: learn/wen.model, frame: fitted.frame}
  reference_coarse:
    type: bilinear.reconstruct
    foreach: frame
    in: {bilinear: learn/data/bilinear.bilinear, frame: fitted.frame, topology: learn/data/ingest.topology}
  reference_maps:
    type: tensor.to_mesh
    foreach: [mesh, map]
    in: {mesh: reference_coarse.mesh, map: maps.map}
  reference_wrinkled: {type: mesh.displace, foreach: mesh, in: {mesh: reference_maps.mesh}}
  first_fit: {type: seq.item, in: {frames: fitted.frame}}
  reference_fitted_neutral:
    type: bilinear.reconstruct
    in: {bilinear: learn/data/bilinear.bilinear, frame: first_fit.item, topology: learn/data/ingest.topology}
    params: {expression: neutral}

  # --- 6.3: where the wrinkles are, subdivision there, the transfer -------
  coarse_transfer:
    type: transfer.wrinkles
    in: {target_neutral: target/neutral.mesh, target_frames: target/faces.frames, reference_neutral: reference_fitted_neutral.mesh,
         reference_coarse: reference_coarse.mesh, reference_wrinkled: reference_wrinkled.mesh,
         target_model: target/model.model, reference_model: learn/data/source/model.model}
    params: {lambda: 0}
  subdivided:
    type: mesh.subdivide
    in: {mesh: target/neutral.mesh, frames: target/faces.frames, decide_by: coarse_transfer.frames}
    params: {property: wrinkle}
  transfer:
    type: transfer.wrinkles
    in: {target_neutral: subdivided.mesh, target_frames: subdivided.frames, reference_neutral: reference_fitted_neutral.mesh,
         reference_coarse: reference_coarse.mesh, reference_wrinkled: reference_wrinkled.mesh,
         target_model: target/model.model, reference_model: learn/data/source/model.model}
    params: {lambda: "${lambda}"}

  # --- pictures: the target coarse and wrinkled (Fig. 11 style) ------------
  coarse_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: target/faces.frames, frame_on: target/neutral.mesh}
    params: {width: "${render_width}", height: "${render_height}"}
  wrinkled_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: transfer.frames, frame_on: target/neutral.mesh}
    params: {width: "${render_width}", height: "${render_height}"}
  reference_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: reference_wrinkled.mesh, frame_on: reference_neutral.mesh}
    params: {width: "${render_width}", height: "${render_height}"}
  # The wrinkle displacement colour-mapped (blue furrows, red crests, ±0.3 mm):
  # furrows a tenth of a millimetre deep hardly shade at this size.
  wrinkle_map_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: transfer.frames, frame_on: target/neutral.mesh}
    params: {width: "${render_width}", height: "${render_height}", property: wrinkle, range: 0.03}
  reference_map_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: reference_maps.mesh, frame_on: reference_neutral.mesh}
    params: {width: "${render_width}", height: "${render_height}", property: displacement, range: 0.03}
