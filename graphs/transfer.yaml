# Wrinkles for a face of another topology (paper section 6), from the models
# graphs/train.yaml trains (same vars: its cached results are reused):
# each target expression is transferred onto the reference (Eq. 11,
# transfer.expression), fitted (Eq. 12-13), its wrinkle map predicted
# (WEN -> decoder) and put on the reconstructed reference face (S^_e ->
# S^_{e+w}), and the wrinkles go over to the target (Eq. 14, transfer.wrinkles).
#
#   furrow run graphs/transfer.yaml --out X
#
# The target here is a procedural face of another resolution and identity.
vars:
  face: procedural
  ict_folder: ../../../shared/data/ict-facekit-face   # relative to graphs/lib
  subjects: 6
  seconds: 24
  model_subjects: 40
  map_size: 64
  loss: edge
  vae_epochs: 100
  wen_epochs: 60
  seed: 1
  target_rows: 70           # the target's grid rows (the reference has 108)
  lambda: 0                 # 0: Eq. 14 per expression (an animation uses Eq. 15: graphs/animate.yaml)

include:
  learn:
    file: lib/learn.yaml
    vars:
      face: "${face}"
      ict_folder: "${ict_folder}"
      subjects: "${subjects}"
      seconds: "${seconds}"
      model_subjects: "${model_subjects}"
      map_size: "${map_size}"
      loss: "${loss}"
      vae_epochs: "${vae_epochs}"
      wen_epochs: "${wen_epochs}"
      seed: "${seed}"

nodes:
  # --- the target: another resolution and identity, four expressions -----
  target_model: {type: face.procedural, params: {rows: "${target_rows}"}}
  target_neutral:
    type: face.instance
    in: {model: target_model.model}
    params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]}
  target_expressions:
    type: face.expression_set
    in: {model: target_model.model}
    params:
      expressions:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
  target_faces:
    type: face.instance
    foreach: expression
    in: {model: target_model.model, expression: target_expressions.expressions}
    params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]}

  # --- 6.1: the reference with each target expression (Eq. 11) -----------
  reference_neutral: {type: face.instance, in: {model: learn/data/source/model.model}}
  registered_neutral:
    type: mesh.register
    in: {source: reference_neutral.mesh, target: target_neutral.mesh,
         source_model: learn/data/source/model.model, target_model: target_model.model}
  deformed:
    type: transfer.expression
    foreach: target_expression
    in: {reference: reference_neutral.mesh, target_neutral: target_neutral.mesh, target_expression: target_faces.mesh,
         reference_model: learn/data/source/model.model, target_model: target_model.model,
         registered_neutral: registered_neutral.registered}

  # --- 6.2: fit (Eq. 12-13), predict the wrinkle map, build S^_e, S^_{e+w} --
  frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: deformed.expression}}
  fitted:
    type: bilinear.fit
    foreach: frame
    in: {bilinear: learn/data/bilinear.bilinear, frame: frames.frame}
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

  # --- 6.3: the wrinkles onto the target (Eq. 14) --------------------------
  transfer:
    type: transfer.wrinkles
    in: {target_neutral: target_neutral.mesh, target_frames: target_faces.mesh, reference_neutral: reference_fitted_neutral.mesh,
         reference_coarse: reference_coarse.mesh, reference_wrinkled: reference_wrinkled.mesh,
         target_model: target_model.model, reference_model: learn/data/source/model.model}
    params: {lambda: "${lambda}"}

  # --- pictures: the target coarse and wrinkled (Fig. 11 style) ------------
  coarse_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: target_faces.mesh}
    params: {width: 280, height: 350}
  wrinkled_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: transfer.frames}
    params: {width: 280, height: 350}
  reference_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: reference_wrinkled.mesh}
    params: {width: 280, height: 350}
  coarse_row: {type: image.row, in: {images: coarse_renders.image}}
  wrinkled_row: {type: image.row, in: {images: wrinkled_renders.image}}
  reference_row: {type: image.row, in: {images: reference_renders.image}}

outputs:
  registration: {from: registered_neutral.metrics}
  transfer: {from: transfer.metrics, metrics_prefix: transfer_}
  target_wrinkled: transfer.frames
  predicted_maps: maps.map
  renders_target_coarse: coarse_row.image
  renders_target_wrinkled: wrinkled_row.image
  renders_reference_wrinkled: reference_row.image
