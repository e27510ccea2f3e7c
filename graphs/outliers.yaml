# The paper's Fig. 14: faces beyond what the learning saw, with the WEN's
# novelty score beside each and the error of its prediction. The demo's
# models (the same vars as graphs/demo.yaml, so its cache serves) predict a
# brow raise for faces drawn ever further from the training spread (1, 3 and
# 4.5 SD of the identity modes), for a face at 95 (the training's ages end at
# 65) and for an expression combination never captured; each against its
# truth (procedural data: known).
#
#   furrow run graphs/outliers.yaml --out O
#
# O/renders_outliers_true.png, O/renders_outliers_predicted.png (colour-
# mapped wrinkle displacement, ±0.3 mm; the predicted row captioned with the
# novelty score and its parts: identity in RMS SD, expression against its
# limit, years outside the trained ages) and O/maps_outliers_error.png
# (|predicted − true|, 0 to 0.3 mm), a column per face in the order above.
# O/metrics.json: per face (000 ... 007) novelty_score_NNN, novelty_unusual_NNN,
# kept_NNN (the share of the true depth kept) and rms_NNN (the error, cm), and
# per group: normal_kept, far_kept (3 and 4.5 SD), normal_novelty_max,
# far_novelty_min.
# About 30 s on 2 cores with the demo's models cached (make demo first).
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
  expression: browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
  never_captured: browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1+mouthSmile_L=1+mouthSmile_R=1+jawOpen=1
  old_age: 95

include:
  learn: {file: lib/learn.yaml}

defaults:
  render.mesh: {width: 328, height: 410}

nodes:
  raise: {type: face.expression_set, in: {model: learn.model}, params: {expressions: ["${expression}"]}}
  combination: {type: face.expression_set, in: {model: learn.model}, params: {expressions: ["${never_captured}"]}}
  normal_people: {type: face.subjects, in: {model: learn.model}, params: {count: 2, seed: 901, spread: 1}}
  far_people: {type: face.subjects, in: {model: learn.model}, params: {count: 2, seed: 902, spread: 3}}
  farther_people: {type: face.subjects, in: {model: learn.model}, params: {count: 2, seed: 903, spread: 4.5}}
  normal_grid: {type: face.grid, in: {identities: normal_people.identities, expressions: raise.expressions}, params: {ages: ["${age}"]}}
  far_grid: {type: face.grid, in: {identities: far_people.identities, expressions: raise.expressions}, params: {ages: ["${age}"]}}
  farther_grid: {type: face.grid, in: {identities: farther_people.identities, expressions: raise.expressions}, params: {ages: ["${age}"]}}
  old_grid: {type: face.grid, in: {identities: normal_people.identities, expressions: raise.expressions}, params: {ages: ["${old_age}"], subjects: 1}}
  combination_grid:
    {type: face.grid, in: {identities: normal_people.identities, expressions: combination.expressions}, params: {ages: ["${age}"], subjects: 1}}

  # The eight faces in order: 2 normal, 2 at 3 SD, 2 at 4.5 SD, one old, one combination.
  far_ids: {type: seq.concat, in: {first: far_grid.identities, second: farther_grid.identities}}
  far_exps: {type: seq.concat, in: {first: far_grid.expressions, second: farther_grid.expressions}}
  far_ages: {type: seq.concat, in: {first: far_grid.ages, second: farther_grid.ages}}
  odd_ids: {type: seq.concat, in: {first: old_grid.identities, second: combination_grid.identities}}
  odd_exps: {type: seq.concat, in: {first: old_grid.expressions, second: combination_grid.expressions}}
  odd_ages: {type: seq.concat, in: {first: old_grid.ages, second: combination_grid.ages}}
  outer_ids: {type: seq.concat, in: {first: far_ids.frames, second: odd_ids.frames}}
  outer_exps: {type: seq.concat, in: {first: far_exps.frames, second: odd_exps.frames}}
  outer_ages: {type: seq.concat, in: {first: far_ages.frames, second: odd_ages.frames}}
  ids: {type: seq.concat, in: {first: normal_grid.identities, second: outer_ids.frames}}
  exps: {type: seq.concat, in: {first: normal_grid.expressions, second: outer_exps.frames}}
  ages: {type: seq.concat, in: {first: normal_grid.ages, second: outer_ages.frames}}

  # --- each face's truth, fitted on its own (its identity at rest on about
  # 1,000 vertices, Eq. 12; the expression for it, Eq. 13), its map predicted
  truth:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: learn.model, identity: ids.frames, expression: exps.frames, age: ages.frames}
  frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: truth.coarse}}
  neutral: {type: face.instance, foreach: identity, in: {model: learn.model, identity: ids.frames}}
  neutral_frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: neutral.mesh}}
  neutral_fitted:
    {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: neutral_frames.frame}, params: {identity: frame, markers: dense}}
  fitted:
    {type: bilinear.fit, foreach: [frame, identity], in: {bilinear: learn.bilinear, frame: frames.frame, identity: neutral_fitted.frame}}
  predicted_maps:
    type: wen.predict
    foreach: [frame, age]
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: fitted.frame, age: ages.frames}
  predicted: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: truth.coarse, map: predicted_maps.map}}
  true_maps: {type: tensor.from_mesh, foreach: mesh, in: {mesh: truth.coarse}, params: {size: "${map_size}"}}
  error_maps: {type: map.diff, foreach: [a, b], in: {a: predicted_maps.map, b: true_maps.map}, params: {absolute: true}}
  errors: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: truth.coarse, map: error_maps.map}, params: {property: error}}

  # --- the numbers ----------------------------------------------------------
  kept: {type: mesh.kept_depth, in: {meshes: predicted.mesh, truths: truth.coarse}}
  novelty: {type: metrics.gather, in: {frames: predicted_maps.novelty}, params: {stats: [max], per_frame: true}}
  normal_predicted: {type: seq.slice, in: {frames: predicted.mesh}, params: {stop: 2}}
  normal_truth: {type: seq.slice, in: {frames: truth.coarse}, params: {stop: 2}}
  far_predicted: {type: seq.slice, in: {frames: predicted.mesh}, params: {start: 2, stop: 6}}
  far_truth: {type: seq.slice, in: {frames: truth.coarse}, params: {start: 2, stop: 6}}
  normal_kept: {type: mesh.kept_depth, in: {meshes: normal_predicted.frames, truths: normal_truth.frames}}
  far_kept: {type: mesh.kept_depth, in: {meshes: far_predicted.frames, truths: far_truth.frames}}
  normal_scores: {type: seq.slice, in: {frames: predicted_maps.novelty}, params: {stop: 2}}
  far_scores: {type: seq.slice, in: {frames: predicted_maps.novelty}, params: {start: 2, stop: 6}}
  normal_novelty: {type: metrics.gather, in: {frames: normal_scores.frames}, params: {stats: [max]}}
  far_novelty: {type: metrics.gather, in: {frames: far_scores.frames}, params: {stats: [min]}}
  all_metrics:
    type: metrics.merge
    in: {per_face_: kept.metrics, novelty_: novelty.metrics, normal_: normal_kept.metrics, far_: far_kept.metrics,
         normal_novelty_: normal_novelty.metrics, far_novelty_: far_novelty.metrics}
  summary:
    type: metrics.select
    in: {metrics: all_metrics.metrics}
    params:
      names: [normal_kept, far_kept, normal_novelty_novelty_score_max=normal_novelty_max,
              far_novelty_novelty_score_min=far_novelty_min]
  per_face:
    type: metrics.select
    in: {metrics: all_metrics.metrics}
    params:
      names: [novelty_novelty_score_000=novelty_score_000, novelty_novelty_score_001=novelty_score_001,
              novelty_novelty_score_002=novelty_score_002, novelty_novelty_score_003=novelty_score_003,
              novelty_novelty_score_004=novelty_score_004, novelty_novelty_score_005=novelty_score_005,
              novelty_novelty_score_006=novelty_score_006, novelty_novelty_score_007=novelty_score_007,
              novelty_novelty_unusual_000=novelty_unusual_000, novelty_novelty_unusual_001=novelty_unusual_001,
              novelty_novelty_unusual_002=novelty_unusual_002, novelty_novelty_unusual_003=novelty_unusual_003,
              novelty_novelty_unusual_004=novelty_unusual_004, novelty_novelty_unusual_005=novelty_unusual_005,
              novelty_novelty_unusual_006=novelty_unusual_006, novelty_novelty_unusual_007=novelty_unusual_007,
              per_face_kept_000=kept_000, per_face_kept_001=kept_001, per_face_kept_002=kept_002, per_face_kept_003=kept_003,
              per_face_kept_004=kept_004, per_face_kept_005=kept_005, per_face_kept_006=kept_006, per_face_kept_007=kept_007]

  # --- the pictures ---------------------------------------------------------
  predicted_renders: {type: render.mesh, foreach: mesh, in: {mesh: predicted.mesh}, params: {property: displacement, range: 0.03}}
  captioned:
    type: image.caption
    foreach: [image, metrics]
    in: {image: predicted_renders.image, metrics: predicted_maps.novelty}
    params: {text: "score {novelty_score:.1f}\nid {novelty_identity:.1f} SD, exp {novelty_expression:.1f}\nage +{novelty_age:.0f} y"}

outputs:
  metrics: summary.metrics
  per_face: per_face.metrics
  renders_outliers_true: {from: truth.coarse, picture: {property: displacement, range: 0.03}}
  renders_outliers_predicted: {from: captioned.image, picture: true}
  maps_outliers_error: {from: errors.mesh, picture: {property: error, color_map: sequential, range: 0.03}}
