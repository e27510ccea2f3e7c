# The paper's section 6 on one target (a face of another topology, from
# lib/target_${target}.yaml or target_file), with the models lib/learn.yaml trains (its vars
# come from the including graph): 6.1 each target expression given to the
# reference (Eq. 11); 6.2 fitted (Eq. 12-13), its wrinkle map predicted, S^_e
# and S^_{e+w} built; 6.3 a first transfer says where the target needs
# subdivision, one decision for all frames, and the wrinkles go onto the
# subdivided target (Eq. 15; Eq. 14 with lambda 0, and eq14 beside it).
# A target file (target_file) has the vars rows, keyframes, transition,
# hold, fps and the outputs model, neutral, pieces, faces, expressions,
# landmarks and landmark_render; this file's interface relays them as
# target_<name>, and what only some targets have as optional entries.
vars:
  target: procedural            # procedural | ict | mediapipe | mesh | head (lib/target_*.yaml)
  target_file: !path "target_${target}.yaml"   # or a target graph of your own (see lib/target_mesh.yaml)
  target_rows: 70               # procedural target's grid rows (the reference has 108)
  keyframes: [browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]
  transition: 0                 # frames eased between keyframes (0: one frame per keyframe)
  hold: 1
  fps: 30
  lambda: 0.2                   # Eq. 15's temporal weight (the paper's); separate expressions: 0
  # A registration per frame as the paper's (and trackers') instead of one
  # for all frames: the target's points on the reference slide by a smooth
  # random field of this RMS (cm), another each frame, the same for Eq. 14
  # and Eq. 15 (graphs/paper/fig09.yaml). 0: one registration.
  registration_jitter: 0
  target_units: auto            # the target's unit if known (mm, cm, m, in, ft): checked against its size
  reference_units: cm           # the learned reference's (every bundled model is in cm)
  reference_subject: 0          # the captured subject (row of learn.captured_subjects) that is the reference
  age: 35                       # the age the wrinkles are predicted for (years; the WEN learned from 20-80)
  # Whose identity the WEN takes: false, the reference's (the paper); true,
  # the target's own shape fitted in the bilinear model (Eq. 12 on the
  # registered target), so that two targets with one expression get wrinkles
  # of their own.
  own_identity: false
  # Per-region gain on the predicted map (map.region_gain) and on what the
  # transfer brings to the target, in its own regions (transfer.wrinkles'
  # gains): {forehead: 1.5, nasolabial_L: 0}; regions forehead,
  # glabella, crows_feet_L/R, under_eye_L/R, nasolabial_L/R, cheek_L/R, chin.
  wrinkle_gain: {}
  # An input outside what the WEN learned (identity, expression, age) is a
  # warning naming it; strict makes it an error.
  strict: false
  render_width: 820             # the pictures (a video's frames can be smaller)
  render_height: 1024

include:
  learn: learn.yaml
  target: {file: "${target_file}", vars: {rows: "${target_rows}"}}

defaults:
  render.mesh: {width: "${render_width}", height: "${render_height}"}

nodes:
  # --- 6.1: the reference with each target expression (Eq. 11) -----------
  # The reference is a captured subject, whose wrinkles the WEN knows (the
  # demo's brow raise kept 0.55 of the true depth; the model's mean face 0.05).
  reference_identity: {type: matrix.row, in: {matrix: learn.captured_subjects}, params: {row: "${reference_subject}"}}
  reference_neutral: {type: face.instance, in: {model: learn.model, identity: reference_identity.vector}}
  registered_neutral:
    type: mesh.register
    in: {source: reference_neutral.mesh, target: target.neutral, source_model: learn.model, target_model: target.model}
    params: {source_units: "${reference_units}", target_units: "${target_units}"}
  deformed:
    type: transfer.expression
    foreach: target_expression
    in: {reference: reference_neutral.mesh, target_neutral: target.neutral, target_expression: target.faces,
         reference_model: learn.model, target_model: target.model, registered_neutral: registered_neutral.registered}

  # --- 6.2: fit (Eq. 12-13), predict the wrinkle map, build S^_e, S^_{e+w} --
  # One identity for the target (its frames are one individual), then each frame's expression.
  frames: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: deformed.expression}}
  # The identity refined on the whole face of its most neutral frames, as the
  # learning's captures are (dataset.yaml's fit_identity_frames).
  target_identity:
    {type: bilinear.fit_identity, in: {bilinear: learn.bilinear, frames: frames.frame}, params: {identity_frames: 3}}
  fitted: {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: target_identity.frames}}
  # The target's own identity: the reference registered onto the target's
  # neutral has the reference's topology and the target's shape.
  target_shape: {type: capture.frame_from_mesh, in: {mesh: registered_neutral.registered}, params: {subject: target}}
  target_own_identity:
    {type: bilinear.fit, in: {bilinear: learn.bilinear, frame: target_shape.frame}, params: {identity: frame, markers: dense}}
  maps:
    type: wen.predict
    foreach: frame
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: fitted.frame, identity: target_own_identity.frame}
    params: {age: "${age}", identity_from_input: "${own_identity}", strict: "${strict}"}
  reference_coarse:
    {type: bilinear.reconstruct, foreach: frame, in: {bilinear: learn.bilinear, frame: fitted.frame, topology: learn.topology}}
  # Static skin stays static: where the coarse face does not deform (strain
  # between Ŝ_n and Ŝ_e below 0.5%, blending in by 2%) the map is the
  # subject's neutral one; the WEN's maps otherwise change the fine texture
  # everywhere with the expression. The paper's prediction alone:
  # --set <include>/static_skin.strain_to=0.
  neutral_frame: {type: bilinear.neutral_frame, in: {bilinear: learn.bilinear, frame: first_fit.item}}
  neutral_map:
    type: wen.predict
    in: {vae: learn.vae.model, wen: learn.wen.model, frame: neutral_frame.frame, identity: target_own_identity.frame}
    params: {age: "${age}", identity_from_input: "${own_identity}", strict: "${strict}"}
  static_skin:
    type: map.static_skin
    foreach: [map, mesh]
    in: {map: maps.map, neutral_map: neutral_map.map, mesh: reference_coarse.mesh, neutral: reference_fitted_neutral.mesh}
  reference_maps: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: reference_coarse.mesh, map: static_skin.map}}
  reference_wrinkled: {type: mesh.displace, foreach: mesh, in: {mesh: reference_maps.mesh}}
  # Region gains: on the reference's map for its pictures and the maps
  # written out; on the target by the transfer itself, in the target's own
  # regions (a gain on the reference alone reaches the target smeared by the
  # transfer's least squares: a region off kept 4-11% of its wrinkles).
  gained: {type: map.region_gain, foreach: map, in: {map: static_skin.map, model: learn.model}, params: {gains: "${wrinkle_gain}"}}
  gained_reference_maps: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: reference_coarse.mesh, map: gained.map}}
  gained_reference_wrinkled: {type: mesh.displace, foreach: mesh, in: {mesh: gained_reference_maps.mesh}}
  first_fit: {type: seq.item, in: {frames: fitted.frame}}
  reference_fitted_neutral:
    type: bilinear.reconstruct
    in: {bilinear: learn.bilinear, frame: first_fit.item, topology: learn.topology}
    params: {expression: neutral}

  # --- 6.3: where the wrinkles are, subdivision there, the transfer -------
  coarse_transfer:
    type: transfer.wrinkles
    in: {target_neutral: target.neutral, target_frames: target.faces, reference_neutral: reference_fitted_neutral.mesh,
         reference_coarse: reference_coarse.mesh, reference_wrinkled: reference_wrinkled.mesh,
         target_model: target.model, reference_model: learn.model}
    params: {lambda: 0, gains: "${wrinkle_gain}"}
  subdivided:
    type: mesh.subdivide
    in: {mesh: target.neutral, frames: target.faces, decide_by: coarse_transfer.frames, units_scale: registered_neutral.units_scale}
    params: {property: wrinkle}   # epsilon, rule, levels: mesh.subdivide's (--set <include>/subdivided.epsilon=...)
  transfer:
    type: transfer.wrinkles
    in: &subdivided_in
      {target_neutral: subdivided.mesh, target_frames: subdivided.frames, reference_neutral: reference_fitted_neutral.mesh,
       reference_coarse: reference_coarse.mesh, reference_wrinkled: reference_wrinkled.mesh,
       target_model: target.model, reference_model: learn.model}
    params: {lambda: "${lambda}", gains: "${wrinkle_gain}", registration_jitter: "${registration_jitter}"}
  eq14: {type: transfer.wrinkles, in: *subdivided_in, params: {lambda: 0, gains: "${wrinkle_gain}", registration_jitter: "${registration_jitter}"}}   # with lambda 0 it is `transfer` (one node)
  # The target's other pieces (eyeballs, teeth: lib/target_mesh.yaml), none
  # for most targets, back on every frame, each carried rigidly with the face
  # part nearest to it.
  whole: {type: mesh.carry_pieces, foreach: frame, in: {rest: subdivided.mesh, frame: transfer.frames, pieces: target.pieces}}
  whole_coarse: {type: mesh.carry_pieces, foreach: frame, in: {rest: target.neutral, frame: target.faces, pieces: target.pieces}}

  # --- pictures: the target coarse and wrinkled (Fig. 11 style); the wrinkle
  # displacement colour-mapped (blue furrows, red crests, ±0.3 mm); seen
  # from the target face's front, whichever axis it looks along ----------
  facing: {type: face.facing, in: {model: target.model}}
  coarse_renders: {type: render.mesh, foreach: mesh, in: {mesh: whole_coarse.mesh, frame_on: target.neutral, facing: facing.facing}}
  wrinkled_renders: {type: render.mesh, foreach: mesh, in: {mesh: whole.mesh, frame_on: target.neutral, facing: facing.facing}}
  reference_renders: {type: render.mesh, foreach: mesh, in: {mesh: gained_reference_wrinkled.mesh, frame_on: reference_neutral.mesh}}
  wrinkle_map_renders:
    {type: render.mesh, foreach: mesh, in: {mesh: transfer.frames, frame_on: target.neutral, facing: facing.facing},
     params: {property: wrinkle, range: 0.03}}
  eq14_map_renders:
    {type: render.mesh, foreach: mesh, in: {mesh: eq14.frames, frame_on: target.neutral, facing: facing.facing},
     params: {property: wrinkle, range: 0.03}}
  reference_map_renders: {type: render.mesh, foreach: mesh, in: {mesh: gained_reference_maps.mesh, frame_on: reference_neutral.mesh},
                          params: {property: displacement, range: 0.03}}

outputs:   # the interface (an entry naming a node: its ports)
  # The learning's (lib/learn.yaml):
  reference_model: learn.model                      # the reference's face model, the learning's data
  bilinear: learn.bilinear
  vae: learn.vae                                    # .model, .history, .metrics
  wen: learn.wen
  eval: learn.eval                                  # .vertex_metrics, ...
  eval_unseen: learn.eval_unseen
  # The target's (every target file has these; see lib/target_mesh.yaml):
  target_model: target.model
  target_neutral: target.neutral
  target_pieces: target.pieces
  target_faces: target.faces
  target_expressions: target.expressions
  target_landmarks: target.landmarks                # .landmarks, .residual, .marked, .metrics
  target_landmark_render: target.landmark_render
  # ... and what only some have: absent where target_file's lacks it.
  target_expression_metrics: {from: target.expression_metrics, optional: true}   # expressions borrowed: Eq. 11's check
  target_donor_registration: {from: target.donor_registration, optional: true}
  target_true_wrinkles: {from: target.true_wrinkles, optional: true}             # a procedural target's truth: .detailed, .coarse
  target_dense_neutral: {from: target.dense_neutral, optional: true}
  target_dense_true_wrinkles: {from: target.dense_true_wrinkles, optional: true}
  reference_identity: reference_identity.vector
  reference_neutral: reference_neutral.mesh
  registered_neutral: registered_neutral            # .registered, .metrics
  target_identity: target_identity                  # .metrics
  fitted: fitted.frame                              # each frame fitted (Eq. 12-13): what the WEN takes
  maps: gained.map                                  # the predicted maps, region gains applied
  static_skin: static_skin                          # .map (before region gains), .gate, .metrics (static_share)
  gain_maps: gained.gain_map                        # where the gains apply (1: none)
  target_own_identity: target_own_identity.frame     # the target fitted in the bilinear model (own_identity)
  reference_coarse: reference_coarse.mesh
  reference_maps: reference_maps.mesh                # the predicted wrinkles on S^_e, before region gains
  gained_reference_maps: gained_reference_maps.mesh  # with them (the reference's pictures)
  reference_wrinkled: reference_wrinkled.mesh        # S^_{e+w} as transferred (the gains apply on the target)
  reference_fitted_neutral: reference_fitted_neutral.mesh
  coarse_transfer: coarse_transfer                  # .frames, .metrics
  subdivided: subdivided                            # .mesh, .frames, .metrics
  transfer: transfer
  eq14: eq14
  whole: whole.mesh                                  # transfer.frames with the target's other pieces
  whole_coarse: whole_coarse.mesh                    # target.faces with them
  coarse_renders: coarse_renders.image
  wrinkled_renders: wrinkled_renders.image
  reference_renders: reference_renders.image
  wrinkle_map_renders: wrinkle_map_renders.image
  eq14_map_renders: eq14_map_renders.image
  reference_map_renders: reference_map_renders.image
