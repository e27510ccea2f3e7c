# `make demo`: the whole method on the embedded procedural data, small
# enough for about 10 minutes on 2 cores (seconds when cached).
#   data (3 subjects, 48 s each) -> VAE + WEN (128² maps) -> for a face of
#   another topology (64 grid rows against the reference's 108, another
#   identity): four expressions and a 48-frame animation, each given to the
#   reference (Eq. 11), fitted (Eq. 12-13), wrinkles predicted, the target
#   subdivided where they are and the wrinkles transferred (Eq. 14; Eq. 15
#   for the animation).
#
#   furrow run graphs/demo.yaml --out out/demo
#
# out/demo/metrics.json (the paper's comparisons as numbers):
#   dt_expression_rms_extended / _original / _registration_only   Fig. 5, 6 (cm; _relative too)
#   registration_marker_rms, registration_surface_rms / _max (every
#   vertex, floating ones too), registration_rejected_fraction      6.1 (cm)
#   fit_identity_spread (one identity for the target's frames vs one
#   each), fit_identity_marker_rms / fit_frame_identity_marker_rms  6.2
#   transfer_wrinkle_rms / _without_subdivision, wrinkle_kept / ...  Fig. 7
#   temporal_jitter_eq14 / _eq15                                     Fig. 9 (cm)
#   subdivided_faces, input_faces
#   reference_learned_kept / _rms / _truth_rms / _min_frame_kept: the
#   WEN's wrinkles on the reference (a captured subject) for the four
#   expressions against that subject's true wrinkles for them
#   tensor_roundtrip_kept, vae_vertex_kept, wen_vertex_kept (and
#   *_vertex_rms): on the learning's test frames, what of the true
#   wrinkles' depth survives at the reference's vertices (the maps alone,
#   the VAE, the WEN; 1 = all)
# Pictures: renders_reference_wrinkled.png against
# renders_reference_true_wrinkles.png (the learned wrinkles and the truth on
# one face; maps_reference_* colour-mapped), renders_reference_expressions_{true,extended,original,
# registration_only}.png (Fig. 5, 6); renders_*.png (coarse, wrinkled, the
# reference, the target's own ground truth: Fig. 11 style), maps_*.png (the
# same wrinkles colour-mapped, ±0.3 mm), video.avi (animation: coarse |
# Eq. 14 | Eq. 15), meshes in expressions/ and animation/.
vars:
  subjects: 3
  seconds: 48               # the capture script (46 performances: every expression, both
                            # sides together, four gestures) 2.6 times: a test frame's
                            # expression has another performance in training (measured:
                            # 36 s, the WEN kept 0.65 of the test depth and 0.66 of the
                            # reference's; 48 s 0.81 and 0.78)
  model_subjects: 30
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  target_rows: 64
  animation_transition: 6   # eased frames between the animation's keyframes
  animation_hold: 3         # frames each keyframe is held (6 keys: 48 frames)
  video_width: 328          # each of the video's three panels (the stills take the renderer's 820 x 1024)
  video_height: 410

include:
  stills:
    file: lib/wrinkle_target.yaml
    vars:
      keyframes:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
      lambda: 0               # separate expressions, not an animation: Eq. 14
  animation:
    file: lib/wrinkle_target.yaml
    vars:
      keyframes:
        - neutral
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browInnerUp_L=0.3+browInnerUp_R=0.3
        - browDown_L=1+browDown_R=1+eyeSquint_L=0.5+eyeSquint_R=0.5
        - mouthSmile_L=1+mouthSmile_R=1+cheekSquint_L=0.6+cheekSquint_R=0.6
        - neutral
      transition: "${animation_transition}"
      hold: "${animation_hold}"
      fps: 15
      render_width: "${video_width}"
      render_height: "${video_height}"

nodes:
  # --- Fig. 5 and 6: the reference given the target's expressions, against
  # the truth (the reference performing the same expression weights) ------
  truth:
    type: face.instance
    foreach: expression
    in: {model: stills/learn/data/source/model.model, identity: stills/reference_identity.vector,
         expression: stills/target/expressions.expressions}
  dt_extended:
    type: transfer.expression
    foreach: [target_expression, truth]
    in: &dt_in
      reference: stills/reference_neutral.mesh
      target_neutral: stills/target/neutral.mesh
      target_expression: stills/target/faces.frames
      reference_model: stills/learn/data/source/model.model
      target_model: stills/target/model.model
      registered_neutral: stills/registered_neutral.registered
      truth: truth.mesh
    params: {scheme: extended}
  dt_original:
    type: transfer.expression
    foreach: [target_expression, truth]
    in: *dt_in
    params: {scheme: original}
  # Without deformation transfer: the reference registered onto each T_e.
  registered_expressions:
    type: mesh.register
    foreach: target
    in: {source: stills/reference_neutral.mesh, target: stills/target/faces.frames,
         source_model: stills/learn/data/source/model.model, target_model: stills/target/model.model}
  registration_only:
    type: mesh.distance
    foreach: [mesh, truth]
    in: {mesh: registered_expressions.registered, truth: truth.mesh, rest: stills/reference_neutral.mesh}
  dt_extended_mean: {type: metrics.gather, in: {frames: dt_extended.metrics}, params: {stats: [mean]}}
  dt_original_mean: {type: metrics.gather, in: {frames: dt_original.metrics}, params: {stats: [mean]}}
  registration_only_mean: {type: metrics.gather, in: {frames: registration_only.metrics}, params: {stats: [mean]}}

  # --- Fig. 9: Eq. 14 on the animation's frames beside Eq. 15 -------------
  eq14:
    type: transfer.wrinkles
    in: {target_neutral: animation/subdivided.mesh, target_frames: animation/subdivided.frames,
         reference_neutral: animation/reference_fitted_neutral.mesh, reference_coarse: animation/reference_coarse.mesh,
         reference_wrinkled: animation/reference_wrinkled.mesh, target_model: animation/target/model.model,
         reference_model: animation/learn/data/source/model.model}
    params: {lambda: 0}
  eq14_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: eq14.frames, frame_on: animation/target/neutral.mesh}
    params: {width: "${video_width}", height: "${video_height}", property: wrinkle, range: 0.03}
  video_frames:
    type: image.pair
    foreach: [left, right, third]
    in: {left: animation/coarse_renders.image, right: eq14_renders.image, third: animation/wrinkle_map_renders.image}
  video: {type: video.encode, in: {images: video_frames.image}, params: {fps: 15}}

  # --- the target's own ground-truth wrinkles (procedural: known), to compare
  true_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: stills/target/true_wrinkles.detailed, frame_on: stills/target/neutral.mesh}
  true_dense_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: stills/target/dense_true_wrinkles.detailed, frame_on: stills/target/dense_neutral.mesh}
  true_map_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: stills/target/true_wrinkles.coarse, frame_on: stills/target/neutral.mesh}
    params: {property: displacement, range: 0.03}

  # --- the reference's own true wrinkles for the same expressions (its
  # subject's, procedural: known), beside what the WEN predicted for it ----
  reference_true_wrinkles:
    type: face.wrinkles
    foreach: expression
    in: {model: stills/learn/data/source/model.model, identity: stills/reference_identity.vector,
         expression: stills/target/expressions.expressions}
  reference_learned:
    type: mesh.kept_depth
    in: {meshes: stills/reference_maps.mesh, truths: reference_true_wrinkles.coarse}
  reference_true_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: reference_true_wrinkles.detailed, frame_on: stills/reference_neutral.mesh}
  reference_true_map_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: reference_true_wrinkles.coarse, frame_on: stills/reference_neutral.mesh}
    params: {property: displacement, range: 0.03}

  # --- the learned wrinkle maps applied per pixel to the coarse reference
  # (bump mapping at the map's resolution, no geometry added) ---------------
  reference_bumped_renders:
    type: render.mesh
    foreach: [mesh, map]
    in: {mesh: stills/reference_coarse.mesh, map: stills/maps.map, frame_on: stills/reference_neutral.mesh}

  # --- Fig. 5 and 6: the reference given each expression, three ways -------
  truth_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: truth.mesh, frame_on: stills/reference_neutral.mesh}
  extended_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: dt_extended.expression, frame_on: stills/reference_neutral.mesh}
  original_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: dt_original.expression, frame_on: stills/reference_neutral.mesh}
  registration_only_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: registered_expressions.registered, frame_on: stills/reference_neutral.mesh}
  truth_row: {type: image.row, in: {images: truth_renders.image}}
  extended_row: {type: image.row, in: {images: extended_renders.image}}
  original_row: {type: image.row, in: {images: original_renders.image}}
  registration_only_row: {type: image.row, in: {images: registration_only_renders.image}}

  # --- Fig. 7 and 11: pictures of the expressions --------------------------
  unsubdivided_renders:
    type: render.mesh
    foreach: mesh
    in: {mesh: stills/coarse_transfer.frames, frame_on: stills/target/neutral.mesh}
    params: {property: wrinkle, range: 0.03}
  coarse_row: {type: image.row, in: {images: stills/coarse_renders.image}}
  wrinkled_row: {type: image.row, in: {images: stills/wrinkled_renders.image}}
  unsubdivided_row: {type: image.row, in: {images: unsubdivided_renders.image}}
  reference_row: {type: image.row, in: {images: stills/reference_renders.image}}
  reference_true_row: {type: image.row, in: {images: reference_true_renders.image}}
  reference_true_map_row: {type: image.row, in: {images: reference_true_map_renders.image}}
  true_row: {type: image.row, in: {images: true_renders.image}}
  true_dense_row: {type: image.row, in: {images: true_dense_renders.image}}
  wrinkle_map_row: {type: image.row, in: {images: stills/wrinkle_map_renders.image}}
  reference_map_row: {type: image.row, in: {images: stills/reference_map_renders.image}}
  reference_bumped_row: {type: image.row, in: {images: reference_bumped_renders.image}}
  true_map_row: {type: image.row, in: {images: true_map_renders.image}}
  animation_strip:
    type: seq.slice
    in: {frames: video_frames.image}
    params: {step: 8}
  animation_row: {type: image.row, in: {images: animation_strip.frames}, params: {columns: 2}}

  # --- the numbers, under the names the README promises ---------------------
  expression_metrics:
    type: metrics.merge
    in: {a: dt_extended_mean.metrics, b: dt_original_mean.metrics, c: registration_only_mean.metrics, d: stills/registered_neutral.metrics}
    params: {prefixes: [extended_, original_, registration_only_, ""]}
  still_metrics:
    type: metrics.merge
    in: {a: stills/transfer.metrics, b: stills/coarse_transfer.metrics, c: stills/subdivided.metrics, d: stills/target_identity.metrics}
    params: {prefixes: [subdivided_, unsubdivided_, "", ""]}
  animation_metrics:
    type: metrics.merge
    in: {a: animation/transfer.metrics, b: eq14.metrics, c: animation/subdivided.metrics}
    params: {prefixes: [eq15_, eq14_, animation_]}
  learned_metrics:
    type: metrics.merge
    in: {a: stills/learn/eval.vertex_metrics, b: reference_learned.metrics}
    params: {prefixes: ["", reference_learned_]}
  all_metrics:
    type: metrics.merge
    in: {a: expression_metrics.metrics, b: still_metrics.metrics, c: animation_metrics.metrics, d: learned_metrics.metrics}
  summary:
    type: metrics.select
    in: {metrics: all_metrics.metrics}
    params:
      names:
        - extended_dt_expression_rms_mean=dt_expression_rms_extended
        - original_dt_expression_rms_mean=dt_expression_rms_original
        - registration_only_rms_mean=dt_expression_rms_registration_only
        - extended_dt_expression_relative_mean=dt_expression_relative_extended
        - original_dt_expression_relative_mean=dt_expression_relative_original
        - registration_only_relative_mean=dt_expression_relative_registration_only
        - registration_marker_rms
        - registration_surface_rms
        - registration_surface_max
        - registration_rejected_fraction
        - registration_accepted_rms
        - fit_identity_spread
        - fit_identity_marker_rms
        - fit_frame_identity_marker_rms
        - subdivided_wrinkle_rms=transfer_wrinkle_rms
        - unsubdivided_wrinkle_rms=transfer_wrinkle_rms_without_subdivision
        - subdivided_wrinkle_kept=wrinkle_kept
        - unsubdivided_wrinkle_kept=wrinkle_kept_without_subdivision
        - subdivided_reference_wrinkle_rms=reference_wrinkle_rms
        - eq14_temporal_jitter=temporal_jitter_eq14
        - eq15_temporal_jitter=temporal_jitter_eq15
        - input_faces
        - subdivided_faces
        - animation_subdivided_faces
        - eq15_frames=animation_frames
        - tensor_roundtrip_kept
        - tensor_roundtrip_vertex_rms
        - vae_vertex_kept
        - vae_vertex_rms
        - wen_vertex_kept
        - wen_vertex_rms
        - true_vertex_rms
        - reference_learned_kept
        - reference_learned_rms
        - reference_learned_truth_rms
        - reference_learned_min_frame_kept

outputs:
  summary: {from: summary.metrics}
  renders_target_coarse: coarse_row.image
  renders_target_wrinkled: wrinkled_row.image
  maps_target_wrinkled_without_subdivision: unsubdivided_row.image
  renders_reference_wrinkled: reference_row.image
  renders_reference_wrinkle_maps: reference_bumped_row.image
  renders_reference_true_wrinkles: reference_true_row.image
  maps_reference_true_wrinkles: reference_true_map_row.image
  renders_target_true_wrinkles: true_row.image
  renders_target_true_wrinkles_dense: true_dense_row.image
  renders_reference_expressions_true: truth_row.image
  renders_reference_expressions_extended: extended_row.image
  renders_reference_expressions_original: original_row.image
  renders_reference_expressions_registration_only: registration_only_row.image
  maps_target_wrinkled: wrinkle_map_row.image
  maps_reference_wrinkled: reference_map_row.image
  maps_target_true_wrinkles: true_map_row.image
  renders_animation: animation_row.image
  video: video.video
  expressions: stills/transfer.frames
  animation: animation/transfer.frames
  predicted_maps: stills/maps.map
