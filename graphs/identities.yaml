# The paper's Fig. 10 and what issue 31 asks of identity and age: the demo's
# models (the same vars as graphs/demo.yaml, so its cache serves) predict the
# wrinkles of faces they never saw and of faces they did, for the four demo
# expressions, against the truth (procedural data: known); two faces of
# different identity get wrinkles of their own (the transfer graphs'
# own_identity); one face over ages 20 to 80.
#
#   furrow run graphs/identities.yaml --out I
#
# I/metrics.json: identity_unseen_kept, identity_captured_kept (the least-
# squares slope of predicted against true displacement at the reference's
# vertices, 1 = all of the depth), identity_pattern_correlation (the
# pairwise distances of the predicted maps against those of the true ones),
# identity_own_truth_closer (of the two targets' pairs, one per expression,
# the fraction where each is closer to its own truth than to the other's),
# identity_unseen_pairs_apart (the same over every two faces never captured
# with the same expression, each fitted itself: 0.25 is what chance gives
# two coin tosses), age_monotone, age_ratio_min, age_ratio_max
# (predicted over true RMS at each age), region_gain_error, region_leakage
# (mesh.region_gain_check, the worst of: the reference's vertices with the
# map gained; the target of another topology after transfer, coarse and
# subdivided; _reference, _transferred, _subdivided beside them), ood_auroc, ood_false_warning_rate,
# ood_detection_rate (wen.predict's novelty score telling identities 4 SD
# out, expression combinations never captured and ages 8 and 95 from the
# test split). I/renders_unseen_predicted.png and
# I/renders_unseen_true.png: the grid, a row per face (colour-mapped, ±0.3 mm).
# About 4 minutes on 2 cores with the demo's models cached (make demo first:
# measured after it; most of it the 235 faces' fits at rest on the whole
# face, then the gained target's transfer); cold it trains them first, as
# the demo does (about 6 minutes more).
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  vae_ranks: 1              # processes that train the VAE together (docs/cluster.md, Training on several processes)
  wen_ranks: 1
  wen_epochs: 1000
  seed: 1
  age: 35
  novel_subjects: 10       # faces never captured (another seed than the captured ones')
  target_rows: 64          # the region gains' target of another topology (the demo's: its cache serves)
  # The region gains measured, on the reference and after transfer: one
  # region up, one down, one off, one side only.
  check_gains: {forehead: 2, glabella: 0.5, crows_feet_L: 0, nasolabial_R: 1.5}
  grid_cells: 16           # the pictures: the first 4 of them × the 4 expressions

include:
  learn: {file: lib/learn.yaml}
  # The four expressions on a procedural target of another topology (64 grid
  # rows against the reference's 108, another identity), transferred without
  # and with the region gains (lib/wrinkle_target.yaml, as make demo's stills).
  plain_target:
    file: lib/wrinkle_target.yaml
    vars:
      keyframes: &four_expressions
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
      lambda: 0
      wrinkle_gain: {}
  gained_target:
    file: lib/wrinkle_target.yaml
    vars: {keyframes: *four_expressions, lambda: 0, wrinkle_gain: "${check_gains}"}

nodes:
  expressions:
    type: face.expression_set
    in: {model: learn.model}
    params:
      expressions:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1

  # --- faces never captured, and captured ones, × the four expressions -----
  novel: {type: face.subjects, in: {model: learn.model}, params: {count: "${novel_subjects}", seed: 777}}
  unseen_grid: {type: face.grid, in: {identities: novel.identities, expressions: expressions.expressions}, params: {ages: ["${age}"]}}
  captured_grid:
    type: face.grid
    in: {identities: learn.captured_subjects, expressions: expressions.expressions}
    params: {ages: ["${age}"], subjects: "${novel_subjects}"}

  unseen_truth:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: learn.model, identity: unseen_grid.identities, expression: unseen_grid.expressions, age: unseen_grid.ages}
  captured_truth:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: learn.model, identity: captured_grid.identities, expression: captured_grid.expressions,
         age: captured_grid.ages}
  # Each face fitted as the paper fits a target: its identity at rest (Eq.
  # 12, on about 1,000 of its vertices: the 68 landmarks leave most of its
  # shape unseen), then each expression for that identity (Eq. 13); its map
  # predicted, drawn on its coarse face. (Each identity's neutral is fitted
  # once per expression: a foreach's frames are cached by position, not by
  # content, so the repeats are computed again.)
  unseen_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: unseen_truth.coarse}}
  unseen_neutral: {type: face.instance, foreach: identity, in: {model: learn.model, identity: unseen_grid.identities}}
  unseen_neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: unseen_neutral.mesh}}
  unseen_neutral_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: unseen_neutral_frames.frame}, params: {identity: frame, markers: dense}}
  unseen_fitted:
    {type: bilinear.fit, foreach: [frame, identity], in: {bilinear: learn.bilinear, frame: unseen_frames.frame, identity: unseen_neutral_fitted.frame}}
  unseen_maps:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: unseen_fitted.frame, age: unseen_grid.ages}
  unseen_predicted: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: unseen_truth.coarse, map: unseen_maps.map}}
  captured_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: captured_truth.coarse}}
  captured_neutral: {type: face.instance, foreach: identity, in: {model: learn.model, identity: captured_grid.identities}}
  captured_neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: captured_neutral.mesh}}
  captured_neutral_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: captured_neutral_frames.frame}, params: {identity: frame, markers: dense}}
  captured_fitted:
    {type: bilinear.fit, foreach: [frame, identity], in: {bilinear: learn.bilinear, frame: captured_frames.frame, identity: captured_neutral_fitted.frame}}
  captured_maps:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: captured_fitted.frame, age: captured_grid.ages}
  captured_predicted: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: captured_truth.coarse, map: captured_maps.map}}

  unseen_kept: {type: mesh.kept_depth, in: {meshes: unseen_predicted.mesh, truths: unseen_truth.coarse}}
  captured_kept: {type: mesh.kept_depth, in: {meshes: captured_predicted.mesh, truths: captured_truth.coarse}}
  unseen_patterns: {type: mesh.patterns, in: {results: unseen_predicted.mesh, truths: unseen_truth.coarse}, params: {group_stride: 4}}

  # --- two faces given the same expressions, each taking the WEN's identity
  # from its own shape (wen.predict's identity_from_input, which the transfer
  # graphs' own_identity sets): each closer to its own truth than to the
  # other's? The expression comes, as in the transfer, on the reference (the
  # first captured subject); the identity from each face fitted at rest.
  own_expressions: {type: seq.slice, in: {frames: expressions.expressions}, params: {stop: 2}}
  reference_identity: {type: matrix.row, in: {matrix: learn.captured_subjects}, params: {row: 0}}
  reference_faces:
    {type: face.instance, foreach: expression, in: {model: learn.model, identity: reference_identity.vector, expression: own_expressions.frames}}
  reference_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: reference_faces.mesh}}
  # The reference fitted as the transfer graphs fit it: its identity on its
  # whole face at rest, then each expression for that identity (on the
  # landmarks alone the brow raise's expression kept 0.62 of the reference's
  # own depth, on the whole face 0.98).
  reference_rest: {type: face.instance, in: {model: learn.model, identity: reference_identity.vector}}
  reference_rest_frame: {type: capture.frame_from_mesh, in: {mesh: reference_rest.mesh}}
  reference_rest_fitted:
    {type: bilinear.fit, in: {bilinear: learn.bilinear, frame: reference_rest_frame.frame}, params: {identity: frame, markers: dense}}
  reference_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: reference_frames.frame, identity: reference_rest_fitted.frame}}
  face_a: {type: face.instance, in: {model: learn.model}, params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]}}
  face_b: {type: face.instance, in: {model: learn.model}, params: {identity: [-1.2, 0.8, -0.9, -0.4, 1.1, -0.7]}}
  face_a_frame: {type: capture.frame_from_mesh, in: {mesh: face_a.mesh}}
  face_b_frame: {type: capture.frame_from_mesh, in: {mesh: face_b.mesh}}
  face_a_identity: {type: bilinear.fit, in: {bilinear: learn.bilinear, frame: face_a_frame.frame}, params: {identity: frame, markers: dense}}
  face_b_identity: {type: bilinear.fit, in: {bilinear: learn.bilinear, frame: face_b_frame.frame}, params: {identity: frame, markers: dense}}
  own_maps_a:
    type: wen.predict
    foreach: frame
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: reference_fitted.frame, identity: face_a_identity.frame}
    params: {identity_from_input: true, age: "${age}"}
  own_maps_b:
    type: wen.predict
    foreach: frame
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: reference_fitted.frame, identity: face_b_identity.frame}
    params: {identity_from_input: true, age: "${age}"}
  own_truth_a:
    type: face.wrinkles
    foreach: expression
    in: {model: learn.model, expression: own_expressions.frames}
    params: {identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5], age: "${age}"}
  own_truth_b:
    type: face.wrinkles
    foreach: expression
    in: {model: learn.model, expression: own_expressions.frames}
    params: {identity: [-1.2, 0.8, -0.9, -0.4, 1.1, -0.7], age: "${age}"}
  own_predicted_a: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: own_truth_a.coarse, map: own_maps_a.map}}
  own_predicted_b: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: own_truth_b.coarse, map: own_maps_b.map}}
  own_results: {type: seq.concat, in: {first: own_predicted_a.mesh, second: own_predicted_b.mesh}}
  own_truths: {type: seq.concat, in: {first: own_truth_a.coarse, second: own_truth_b.coarse}}
  # Items 0, 1 (face a) against 2, 3 (face b), expression by expression.
  own_patterns: {type: mesh.patterns, in: {results: own_results.frames, truths: own_truths.frames}, params: {group_stride: 2}}

  # --- one face over ages ---------------------------------------------------
  age_grid:
    type: face.grid
    in: {identities: novel.identities, expressions: expressions.expressions}
    params: {ages: [20, 35, 50, 65, 80], subjects: 1}
  age_raise: {type: seq.slice, in: {frames: age_grid.identities}, params: {stop: 5}}
  age_raise_expressions: {type: seq.slice, in: {frames: age_grid.expressions}, params: {stop: 5}}
  age_raise_ages: {type: seq.slice, in: {frames: age_grid.ages}, params: {stop: 5}}
  age_truth:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: learn.model, identity: age_raise.frames, expression: age_raise_expressions.frames, age: age_raise_ages.frames}
  age_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: age_truth.coarse}}
  age_neutral: {type: face.instance, foreach: identity, in: {model: learn.model, identity: age_raise.frames}}
  age_neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: age_neutral.mesh}}
  age_neutral_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: age_neutral_frames.frame}, params: {identity: frame, markers: dense}}
  age_fitted:
    {type: bilinear.fit, foreach: [frame, identity], in: {bilinear: learn.bilinear, frame: age_frames.frame, identity: age_neutral_fitted.frame}}
  age_maps:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: age_fitted.frame, age: age_raise_ages.frames}
  age_predicted: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: age_truth.coarse, map: age_maps.map}}
  age_kept: {type: mesh.kept_depth, in: {meshes: age_predicted.mesh, truths: age_truth.coarse}}

  # --- region gains: on the reference's vertices (the first novel face's
  # four predicted maps, gained), and after transfer to the target (its
  # coarse transfer: the target's own vertices, before subdivision), each
  # measured in its own face regions ---------------------------------------
  gain_maps: {type: seq.slice, in: {frames: unseen_maps.map}, params: {stop: 4}}
  gain_meshes: {type: seq.slice, in: {frames: unseen_truth.coarse}, params: {stop: 4}}
  gain_applied: {type: map.region_gain, foreach: map, in: {map: gain_maps.frames, model: learn.model}, params: {gains: "${check_gains}"}}
  gain_before: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: gain_meshes.frames, map: gain_maps.frames}}
  gain_after: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: gain_meshes.frames, map: gain_applied.map}}
  gain_reference:
    type: mesh.region_gain_check
    in: {before: gain_before.mesh, after: gain_after.mesh, model: learn.model}
    params: {gains: "${check_gains}"}
  gain_transferred:
    type: mesh.region_gain_check
    in: {before: plain_target.coarse_transfer.frames, after: gained_target.coarse_transfer.frames, model: plain_target.target_model,
         neutral: plain_target.target_neutral}
    params: {gains: "${check_gains}", property: wrinkle}
  # And on the subdivided target the user gets: the gained transfer onto the
  # plain run's subdivision (one topology for both).
  gained_on_plain_subdivision:
    type: transfer.wrinkles
    in: {target_neutral: plain_target.subdivided.mesh, target_frames: plain_target.subdivided.frames,
         reference_neutral: plain_target.reference_fitted_neutral, reference_coarse: plain_target.reference_coarse,
         reference_wrinkled: plain_target.reference_wrinkled, target_model: plain_target.target_model,
         reference_model: learn.model}
    params: {lambda: 0, gains: "${check_gains}"}
  gain_subdivided:
    type: mesh.region_gain_check
    in: {before: plain_target.transfer.frames, after: gained_on_plain_subdivision.frames, model: plain_target.target_model,
         neutral: plain_target.subdivided.mesh}
    params: {gains: "${check_gains}", property: wrinkle}
  gain_both:
    type: metrics.merge
    in: {reference_: gain_reference.metrics, transferred_: gain_transferred.metrics, subdivided_: gain_subdivided.metrics}
  gain_worst:
    type: metrics.largest
    in: {metrics: gain_both.metrics}
    params:
      largest: ["region_gain_error=reference_gain_error,transferred_gain_error,subdivided_gain_error",
                "region_leakage=reference_leakage,transferred_leakage,subdivided_leakage"]

  # --- pictures: the first grid_rows faces never seen, predicted and true ---
  unseen_shown: {type: seq.slice, in: {frames: unseen_predicted.mesh}, params: {stop: "${grid_cells}"}}
  unseen_true_shown: {type: seq.slice, in: {frames: unseen_truth.coarse}, params: {stop: "${grid_cells}"}}

  # --- inputs outside what the WEN learned, against its test split --------
  # (wen.predict's novelty: identities beyond 3 SD, expression combinations
  # never captured, ages outside the trained range) ------------------------
  test_novelty:
    type: wen.predict
    foreach: frame
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: learn.split.test}
  far_people: {type: face.subjects, in: {model: learn.model}, params: {count: 10, seed: 888, spread: 4}}
  combos:
    type: face.expression_set
    in: {model: learn.model}
    params:
      expressions:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1+mouthSmile_L=1+mouthSmile_R=1+jawOpen=1
        - browDown_L=1+browDown_R=1+mouthPucker=1+cheekPuff=1+eyeBlink_L=1
        - eyeWide_L=1+eyeWide_R=1+mouthFrown_L=1+mouthFrown_R=1+noseSneer_L=1+noseSneer_R=1+jawOpen=1
  far_identity_grid: {type: face.grid, in: {identities: far_people.identities, expressions: expressions.expressions}, params: {ages: ["${age}"]}}
  combo_grid: {type: face.grid, in: {identities: novel.identities, expressions: combos.expressions}, params: {ages: ["${age}"]}}
  far_age_grid: {type: face.grid, in: {identities: novel.identities, expressions: expressions.expressions}, params: {ages: [8, 95]}}
  outlier_identities:
    type: seq.concat
    in: {first: far_identity_grid.identities, second: combo_grid.identities}
  outlier_expressions: {type: seq.concat, in: {first: far_identity_grid.expressions, second: combo_grid.expressions}}
  outlier_ages: {type: seq.concat, in: {first: far_identity_grid.ages, second: combo_grid.ages}}
  all_outlier_identities: {type: seq.concat, in: {first: outlier_identities.frames, second: far_age_grid.identities}}
  all_outlier_expressions: {type: seq.concat, in: {first: outlier_expressions.frames, second: far_age_grid.expressions}}
  all_outlier_ages: {type: seq.concat, in: {first: outlier_ages.frames, second: far_age_grid.ages}}
  outlier_faces:
    type: face.instance
    foreach: [identity, expression]
    in: {model: learn.model, identity: all_outlier_identities.frames, expression: all_outlier_expressions.frames}
  outlier_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: outlier_faces.mesh}}
  outlier_neutral: {type: face.instance, foreach: identity, in: {model: learn.model, identity: all_outlier_identities.frames}}
  outlier_neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: outlier_neutral.mesh}}
  outlier_neutral_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: outlier_neutral_frames.frame}, params: {identity: frame, markers: dense}}
  outlier_fitted:
    {type: bilinear.fit, foreach: [frame, identity], in: {bilinear: learn.bilinear, frame: outlier_frames.frame, identity: outlier_neutral_fitted.frame}}
  outlier_novelty:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: outlier_fitted.frame, age: all_outlier_ages.frames}
  ood: {type: metrics.auroc, in: {negatives: test_novelty.novelty, positives: outlier_novelty.novelty}}

  summary:
    type: metrics.merge
    in: {unseen_: unseen_kept.metrics, captured_: captured_kept.metrics, patterns_: unseen_patterns.metrics,
         own_: own_patterns.metrics, age_: age_kept.metrics, ood_: ood.metrics, gains: gain_worst.metrics,
         gain_: gain_both.metrics}
  named:
    type: metrics.select
    in: {metrics: summary.metrics}
    params:
      names: [unseen_kept=identity_unseen_kept, captured_kept=identity_captured_kept,
              patterns_pattern_correlation=identity_pattern_correlation, own_pairs_apart=identity_own_truth_closer,
              patterns_pairs_apart=identity_unseen_pairs_apart,
              age_result_rms_rising=age_monotone, age_truth_rms_rising=age_truth_monotone,
              age_rms_ratio_min=age_ratio_min, age_rms_ratio_max=age_ratio_max,
              region_gain_error, region_leakage, gain_reference_gain_error=region_gain_error_reference,
              gain_transferred_gain_error=region_gain_error_transferred, gain_reference_leakage=region_leakage_reference,
              gain_transferred_leakage=region_leakage_transferred,
              gain_subdivided_gain_error=region_gain_error_subdivided, gain_subdivided_leakage=region_leakage_subdivided,
              ood_auroc, ood_negatives_above=ood_false_warning_rate, ood_positives_above=ood_detection_rate,
              unseen_truth_rms, unseen_result_rms, captured_truth_rms, captured_result_rms]

outputs:
  metrics: {from: named.metrics}
  age_per_frame: {from: age_kept.metrics, metrics_prefix: age_}
  region_gains: {from: gain_both.metrics, metrics_prefix: gain_}   # gain_transferred_ratio_forehead_000 ...: per frame and region   # age_result_rms_000 ... at 20, 35, 50, 65, 80
  own_per_item: {from: own_patterns.metrics, metrics_prefix: own_}   # own_own_distance_000, own_other_distance_000, ...: each prediction to its own truth and the other face's
  renders_unseen_predicted:
    {from: unseen_shown.frames, picture: {property: displacement, range: 0.03, width: 410, height: 512, columns: 4}}
  renders_unseen_true:
    {from: unseen_true_shown.frames, picture: {property: displacement, range: 0.03, width: 410, height: 512, columns: 4}}
