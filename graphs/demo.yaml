# `make demo`: the whole method on the embedded procedural data, small
# enough for about 10 minutes on 2 cores (seconds when cached).
#   data (3 subjects, 48 s each) -> VAE + WEN (128² maps) -> for a face of
#   another topology (64 grid rows against the reference's 108, another
#   identity): four expressions and a 48-frame animation, each given to the
#   reference (Eq. 11), fitted (Eq. 12-13), wrinkles predicted, the target
#   subdivided where they are and the wrinkles transferred (Eq. 14; Eq. 15
#   for the animation), through lib/wrinkle_target.yaml; and the same for a
#   whole head with no landmarks given (lib/target_head.yaml: a brow raise and
#   a smile; renders_head_*, maps_head_*, head_landmarks.png).
#
#   furrow run graphs/demo.yaml --out out/demo
#
# out/demo/metrics.json: the paper's comparisons as numbers (README, "Transfer,
# animation and the demo", lists them: Fig. 5, 6, 7, 9, 6.1, 6.2, the kept depth
# of the learned wrinkles); renders_*.png and maps_*.png: the pictures
# (coarse, wrinkled, the truth; maps_*: colour-mapped, ±0.3 mm); video.avi:
# the animation (coarse | Eq. 14 | Eq. 15); meshes in expressions/, animation/.
vars:
  # Many people, a few seconds each (issue 31): 24 subjects of 6 s, each
  # performing a shuffled mix of the capture script; the last 4 never reach
  # the learning, so what it keeps on faces it never saw is measured
  # (unseen_wen_vertex_kept). Before: 3 subjects of 48 s, the same frames.
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  # Identities in the bilinear model: more than the face's 37 modes, so a
  # fitted face keeps all of its identity (identities.yaml, captured faces:
  # 30 kept 0.79 of their depth, 40 keep 0.83).
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  vae_ranks: 1              # processes that train the VAE together (docs/cluster.md, Training on several processes)
  wen_ranks: 1
  wen_epochs: 1000
  seed: 1
  age: 35                   # the age every face's wrinkles are predicted (and their truths made) for
  own_identity: false       # true: the WEN takes each target's own identity (fitted), not the reference's
  control_expression: browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1   # the controls' rows
  wrinkle_gain: {}          # a gain per face region, e.g. --set 'wrinkle_gain={forehead: 1.5, nasolabial_L: 0}'
  strict: false             # an input outside what the WEN learned: an error rather than a warning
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
  # A whole head (lib/target_head.yaml: a procedural face of another identity
  # closed into a head with scalp, neck and the back of the head), no
  # landmarks given: they are found, and the face region takes the brow
  # raise and the smile and their wrinkles while the rest of the head stays.
  head:
    file: lib/wrinkle_target.yaml
    vars:
      target: head
      keyframes:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - mouthSmile_L=1+mouthSmile_R=1
      lambda: 0

nodes:
  # --- Fig. 5 and 6: the reference given the target's expressions, against
  # the truth (the reference performing the same expression weights) ------
  truth:
    type: face.instance
    foreach: expression
    in: {model: stills.reference_model, identity: stills.reference_identity, expression: stills.target_expressions}
  dt_extended:
    type: transfer.expression
    foreach: [target_expression, truth]
    in: &dt_in
      {reference: stills.reference_neutral, target_neutral: stills.target_neutral, target_expression: stills.target_faces,
       reference_model: stills.reference_model, target_model: stills.target_model,
       registered_neutral: stills.registered_neutral.registered, truth: truth.mesh}
    params: {scheme: extended}
  dt_original: {type: transfer.expression, foreach: [target_expression, truth], in: *dt_in, params: {scheme: original}}
  # Without deformation transfer: the reference registered onto each T_e.
  registered_expressions:
    type: mesh.register
    foreach: target
    in: {source: stills.reference_neutral, target: stills.target_faces,
         source_model: stills.reference_model, target_model: stills.target_model}
  registration_only:
    type: mesh.distance
    foreach: [mesh, truth]
    in: {mesh: registered_expressions.registered, truth: truth.mesh, rest: stills.reference_neutral}
  dt_extended_mean: {type: metrics.gather, in: {frames: dt_extended.metrics}, params: {stats: [mean]}}
  dt_original_mean: {type: metrics.gather, in: {frames: dt_original.metrics}, params: {stats: [mean]}}
  registration_only_mean: {type: metrics.gather, in: {frames: registration_only.metrics}, params: {stats: [mean]}}

  # --- Fig. 9: the animation's frames, coarse | Eq. 14 | Eq. 15 -------------
  video_frames:
    type: image.pair
    foreach: [left, right, third]
    in: {left: animation.coarse_renders, right: animation.eq14_map_renders, third: animation.wrinkle_map_renders}
  video: {type: video.encode, in: {images: video_frames.image}, params: {fps: 15}}

  # --- the reference's own true wrinkles for the same expressions (its
  # subject's, procedural: known), beside what the WEN predicted for it ----
  reference_true_wrinkles:
    type: face.wrinkles
    foreach: expression
    in: {model: stills.reference_model, identity: stills.reference_identity, expression: stills.target_expressions}
    params: {age: "${age}"}
  reference_learned: {type: mesh.kept_depth, in: {meshes: stills.reference_maps, truths: reference_true_wrinkles.coarse}}


  # --- the head: the worst of Eq. 11's checks over its expressions --------
  head_dt_worst: {type: metrics.gather, in: {frames: head.target_expression_metrics}, params: {stats: [max]}}
  animation_strip: {type: seq.slice, in: {frames: video_frames.image}, params: {step: 8}}

  # --- how real the wrinkles look, the learned and the true (wrinkles.realism;
  # docs/wrinkle-model.md has the real figures) --------------------------
  learned_realism:
    type: wrinkles.realism
    in: {model: stills.reference_model, meshes: stills.reference_maps}
    params: {labels: [raise, frown, squint, smile]}
  true_realism:
    type: wrinkles.realism
    in: {model: stills.reference_model, meshes: reference_true_wrinkles.coarse}
    params: {labels: [raise, frown, squint, smile]}

  # --- controls (issue 31): four faces the learning never saw with the same
  # brow raise, one of them at five ages, and the reference's predicted brow
  # raise under region gains; each predicted by the WEN from the face itself
  # (fitted on its own), colour-mapped ------------------------------------
  raise: {type: face.expression_set, in: {model: stills.reference_model}, params: {expressions: ["${control_expression}"]}}
  new_faces: {type: face.subjects, in: {model: stills.reference_model}, params: {count: 4, seed: 777}}
  faces_grid: {type: face.grid, in: {identities: new_faces.identities, expressions: raise.expressions}, params: {ages: ["${age}"]}}
  ages_grid:
    {type: face.grid, in: {identities: new_faces.identities, expressions: raise.expressions}, params: {ages: [20, 35, 50, 65, 80], subjects: 1}}
  control_faces: {type: seq.concat, in: {first: faces_grid.identities, second: ages_grid.identities}}
  control_expressions: {type: seq.concat, in: {first: faces_grid.expressions, second: ages_grid.expressions}}
  control_ages: {type: seq.concat, in: {first: faces_grid.ages, second: ages_grid.ages}}
  control_truth:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: stills.reference_model, identity: control_faces.frames, expression: control_expressions.frames, age: control_ages.frames}
  control_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: control_truth.coarse}}
  # Fitted as a target is: the identity at rest on about 1,000 vertices
  # (Eq. 12), the expression for it (Eq. 13).
  control_neutral: {type: face.instance, foreach: identity, in: {model: stills.reference_model, identity: control_faces.frames}}
  control_neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: control_neutral.mesh}}
  control_neutral_fitted:
    type: bilinear.fit
    foreach: frame
    in: {bilinear: stills.bilinear, frame: control_neutral_frames.frame}
    params: {identity: frame, markers: dense}
  control_fitted:
    type: bilinear.fit
    foreach: [frame, identity]
    in: {bilinear: stills.bilinear, frame: control_frames.frame, identity: control_neutral_fitted.frame}
  control_maps:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: stills.vae.model, wen: stills.wen.model, frame: control_fitted.frame, age: control_ages.frames}
  control_predicted: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: control_truth.coarse, map: control_maps.map}}
  control_renders:
    {type: render.mesh, foreach: mesh, in: {mesh: control_predicted.mesh}, params: {property: displacement, range: 0.03, width: 410, height: 512}}
  identity_strip: {type: seq.slice, in: {frames: control_renders.image}, params: {stop: 4}}
  age_strip: {type: seq.slice, in: {frames: control_renders.image}, params: {start: 4}}
  # The reference's predicted brow raise (the stills' first map) under gains.
  reference_raise_map: {type: seq.item, in: {frames: stills.maps}}
  reference_raise_mesh: {type: seq.item, in: {frames: stills.reference_coarse}}
  gain_none: {type: map.region_gain, in: {map: reference_raise_map.item, model: stills.reference_model}}
  gain_forehead_up: {type: map.region_gain, in: {map: reference_raise_map.item, model: stills.reference_model}, params: {gains: {forehead: 2}}}
  gain_forehead_off: {type: map.region_gain, in: {map: reference_raise_map.item, model: stills.reference_model}, params: {gains: {forehead: 0}}}
  gain_glabella_off:
    {type: map.region_gain, in: {map: reference_raise_map.item, model: stills.reference_model}, params: {gains: {glabella: 0, forehead: 0.5}}}
  gain_mesh_none: {type: tensor.to_mesh, in: {mesh: reference_raise_mesh.item, map: gain_none.map}}
  gain_mesh_up: {type: tensor.to_mesh, in: {mesh: reference_raise_mesh.item, map: gain_forehead_up.map}}
  gain_mesh_off: {type: tensor.to_mesh, in: {mesh: reference_raise_mesh.item, map: gain_forehead_off.map}}
  gain_mesh_glabella: {type: tensor.to_mesh, in: {mesh: reference_raise_mesh.item, map: gain_glabella_off.map}}
  gain_render_none: {type: render.mesh, in: {mesh: gain_mesh_none.mesh, frame_on: stills.reference_neutral}, params: {property: displacement, range: 0.03, width: 410, height: 512}}
  gain_render_up: {type: render.mesh, in: {mesh: gain_mesh_up.mesh, frame_on: stills.reference_neutral}, params: {property: displacement, range: 0.03, width: 410, height: 512}}
  gain_render_off: {type: render.mesh, in: {mesh: gain_mesh_off.mesh, frame_on: stills.reference_neutral}, params: {property: displacement, range: 0.03, width: 410, height: 512}}
  gain_render_glabella:
    {type: render.mesh, in: {mesh: gain_mesh_glabella.mesh, frame_on: stills.reference_neutral}, params: {property: displacement, range: 0.03, width: 410, height: 512}}
  gain_pair_a: {type: image.pair, in: {left: gain_render_none.image, right: gain_render_up.image}}
  gain_pair_b: {type: image.pair, in: {left: gain_render_off.image, right: gain_render_glabella.image}}
  gain_row: {type: image.pair, in: {left: gain_pair_a.image, right: gain_pair_b.image}}
  # Where the regions lie: on the reference (where the map's gains apply)
  # and on the target (where the transfer's apply), each from its own landmarks.
  regions_reference: {type: render.face_regions, in: {mesh: stills.reference_neutral, model: stills.reference_model}, params: {width: 410, height: 512}}
  regions_target: {type: render.face_regions, in: {mesh: stills.target_neutral, model: stills.target_model}, params: {width: 410, height: 512}}
  regions_row: {type: image.pair, in: {left: regions_reference.image, right: regions_target.image}}

  # --- the numbers, under the names the README promises ---------------------
  all_metrics:
    type: metrics.merge
    in: {extended_: dt_extended_mean.metrics, original_: dt_original_mean.metrics, registration_only_: registration_only_mean.metrics,
         registration: stills.registered_neutral.metrics, subdivided_: stills.transfer.metrics,
         unsubdivided_: stills.coarse_transfer.metrics, subdivision: stills.subdivided.metrics, fit: stills.target_identity.metrics,
         eq15_: animation.transfer.metrics, eq14_: animation.eq14.metrics, animation_: animation.subdivided.metrics,
         learned: stills.eval.vertex_metrics, reference_learned_: reference_learned.metrics,
         unseen_: stills.eval_unseen.vertex_metrics,
         head_: head.transfer.metrics, head_expression_: head_dt_worst.metrics, head_landmarks_: head.target_landmarks.metrics}
  summary:
    type: metrics.select
    in: {metrics: all_metrics.metrics}
    params:
      names: [
        extended_dt_expression_rms_mean=dt_expression_rms_extended, original_dt_expression_rms_mean=dt_expression_rms_original,
        registration_only_rms_mean=dt_expression_rms_registration_only,
        extended_dt_expression_relative_mean=dt_expression_relative_extended,
        original_dt_expression_relative_mean=dt_expression_relative_original,
        registration_only_relative_mean=dt_expression_relative_registration_only,
        registration_marker_rms, registration_surface_rms, registration_surface_max, registration_rejected_fraction,
        registration_accepted_rms, fit_identity_spread, fit_identity_marker_rms, fit_frame_identity_marker_rms,
        subdivided_wrinkle_rms=transfer_wrinkle_rms, unsubdivided_wrinkle_rms=transfer_wrinkle_rms_without_subdivision,
        subdivided_wrinkle_kept=wrinkle_kept, unsubdivided_wrinkle_kept=wrinkle_kept_without_subdivision,
        subdivided_reference_wrinkle_rms=reference_wrinkle_rms,
        eq14_temporal_jitter=temporal_jitter_eq14, eq15_temporal_jitter=temporal_jitter_eq15,
        input_faces, subdivided_faces, animation_subdivided_faces, eq15_frames=animation_frames,
        tensor_roundtrip_kept, tensor_roundtrip_vertex_rms, vae_vertex_kept, vae_vertex_rms, wen_vertex_kept, wen_vertex_rms,
        unseen_wen_vertex_kept, unseen_wen_vertex_rms, unseen_true_vertex_rms, unseen_vae_vertex_kept,
        true_vertex_rms, reference_learned_kept, reference_learned_rms, reference_learned_truth_rms, reference_learned_min_frame_kept,
        head_wrinkle_kept, head_wrinkle_rms, head_reference_wrinkle_rms, head_wrinkle_flipped, head_expression_dt_flipped_max,
        head_expression_dt_max_motion_max, head_expression_dt_driving_motion_max, head_landmarks_landmark_search_fit=head_landmark_search_fit,
        head_landmarks_landmark_residual_mean=head_landmark_residual_mean]

outputs:
  summary: {from: summary.metrics}
  realism_learned: {from: learned_realism.metrics, metrics_prefix: learned_}   # learned_raise_forehead_spacing_mm, ...
  realism_true: {from: true_realism.metrics, metrics_prefix: true_}
  # Pictures (picture: draws a sequence of meshes, each rendered, as one row;
  # a sequence of images as one row; the options go to render.mesh and image.row).
  maps_new_faces_brow_raise: {from: identity_strip.frames, picture: true}   # four faces never seen, one brow raise
  maps_age_brow_raise: {from: age_strip.frames, picture: true}              # one of them at 20, 35, 50, 65, 80
  maps_region_gains: gain_row.image                  # the reference's raise: no gain, forehead x2, forehead off, glabella off + forehead x0.5
  renders_face_regions: regions_row.image            # the regions wrinkle_gain names, on the reference and on the target
  renders_target_coarse: {from: stills.coarse_renders, picture: true}
  renders_target_wrinkled: {from: stills.wrinkled_renders, picture: true}
  maps_target_wrinkled_without_subdivision:
    {from: stills.coarse_transfer.frames, picture: {frame_on: stills.target_neutral, property: wrinkle, range: 0.03}}
  renders_reference_wrinkled: {from: stills.reference_renders, picture: true}
  # The learned maps bump-mapped per pixel onto the coarse reference (no geometry added).
  renders_reference_wrinkle_maps: {from: stills.reference_coarse, picture: {map: stills.maps, frame_on: stills.reference_neutral}}
  renders_reference_true_wrinkles: {from: reference_true_wrinkles.detailed, picture: {frame_on: stills.reference_neutral}}
  maps_reference_true_wrinkles:
    {from: reference_true_wrinkles.coarse, picture: {frame_on: stills.reference_neutral, property: displacement, range: 0.03}}
  renders_target_true_wrinkles: {from: stills.target_true_wrinkles.detailed, picture: {frame_on: stills.target_neutral}}
  renders_target_true_wrinkles_dense: {from: stills.target_dense_true_wrinkles.detailed, picture: {frame_on: stills.target_dense_neutral}}
  # Fig. 5 and 6: the reference given the target's expressions.
  renders_reference_expressions_true: {from: truth.mesh, picture: {frame_on: stills.reference_neutral}}
  renders_reference_expressions_extended: {from: dt_extended.expression, picture: {frame_on: stills.reference_neutral}}
  renders_reference_expressions_original: {from: dt_original.expression, picture: {frame_on: stills.reference_neutral}}
  renders_reference_expressions_registration_only: {from: registered_expressions.registered, picture: {frame_on: stills.reference_neutral}}
  maps_target_wrinkled: {from: stills.wrinkle_map_renders, picture: true}
  maps_reference_wrinkled: {from: stills.reference_map_renders, picture: true}
  maps_target_true_wrinkles:
    {from: stills.target_true_wrinkles.coarse, picture: {frame_on: stills.target_neutral, property: displacement, range: 0.03}}
  renders_animation: {from: animation_strip.frames, picture: {columns: 2}}
  renders_head_coarse: {from: head.coarse_renders, picture: true}
  renders_head_wrinkled: {from: head.wrinkled_renders, picture: true}
  maps_head_wrinkled: {from: head.wrinkle_map_renders, picture: true}
  # From three quarters, where a whole head shows as one: scalp, ear side, under the jaw.
  renders_head_wrinkled_three_quarter: {from: head.transfer.frames, picture: {frame_on: head.target_neutral, view: three_quarter}}
  maps_head_wrinkled_three_quarter:
    {from: head.transfer.frames, picture: {frame_on: head.target_neutral, view: three_quarter, property: wrinkle, range: 0.03}}
  head_landmarks: head.target_landmark_render
  head_expressions: head.transfer.frames
  video: video.video
  expressions: stills.transfer.frames
  animation: animation.transfer.frames
  predicted_maps: stills.maps
  training_vae: {from: stills.vae.history, file: training/vae}   # loss per epoch: the run page's curves
  training_wen: {from: stills.wen.history, file: training/wen}
