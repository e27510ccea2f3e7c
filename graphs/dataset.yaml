# The training-data pipeline of the paper (section 4), on data Furrow makes
# itself: face model -> synthetic captures (video + detailed meshes at 30 fps)
# -> ingest at 10 fps -> bilinear model (N-mode SVD) -> fit (one identity per
# subject, one expression per frame, as the paper's section 4) ->
# UV wrinkle maps, with a train/test split by frames.
#
#   furrow run graphs/dataset.yaml --out D                 # procedural face (default)
#   furrow run graphs/dataset.yaml --out D --set face=ict  # ICT-FaceKit, from ict_folder
#
# ict_folder defaults to ../shared/data/ict-facekit-face beside the project
# (written relative to graphs/lib/, where it is used); point it at your own
# FaceXModel folder with --set ict_folder=/absolute/path/to/FaceXModel.
vars:
  face: procedural          # procedural | ict
  ict_folder: !path ../../shared/data/ict-facekit-face   # beside the project
  subjects: 3               # captured subjects
  seconds: 4                # per subject
  capture_fps: 30           # the captured video's rate (ingested at 10 fps)
  model_subjects: 40        # identities in the bilinear model's data tensor
  expression_modes: 25      # expression components the bilinear model keeps (more than the model has: all)
  map_size: 128             # wrinkle maps are map_size x map_size
  keyframe_interval: 0.8    # seconds per expression of the capture script
  split_block: 10           # frames per train/test block
  fit_markers: landmarks    # landmarks (Eq. 12-13 on the 68 markers) | all (every vertex)
  # Each subject's identity solved once more on about 1,000 vertices over its
  # 3 most neutral frames (bilinear.fit_identity's identity_frames; 0:
  # landmarks only).
  fit_identity_frames: 3
  seed: 1
  age_min: 20               # the captured subjects' ages, drawn uniformly (years)
  age_max: 80
  age_sessions: 1           # sessions per subject (capture.synthesize's sessions), session_years apart in age
  session_years: 30
  held_out_subjects: 0      # the last subjects, held out of the learning entirely (held_out_frames/maps)
  # The capture script: every expression alone, both sides of every sided
  # pair together, and these whole-face gestures a capture session asks for
  # (names shared by the procedural face and ICT-FaceKit). Measured on the
  # demo: with single expressions only, the reference given a full brow
  # raise kept 0.00 of its true forehead depth (a training subject 0.01).
  gestures: &gestures
    - browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R   # raised brows
    - browDown_L+browDown_R+noseSneer_L=0.4+noseSneer_R=0.4     # scowl
    - eyeSquint_L+eyeSquint_R+cheekSquint_L+cheekSquint_R       # squint
    - mouthSmile_L+mouthSmile_R+cheekSquint_L=0.6+cheekSquint_R=0.6   # smile with the eyes
  # Every session opens with these, at full strength, before its shuffled
  # script: with a few seconds per person the script reaches a third of the
  # performances, so a gesture was seen on a third of the people (issue 31).
  opening: *gestures

include:
  source:
    file: "lib/face_${face}.yaml"

nodes:
  # --- captures ---------------------------------------------------------
  captured_subjects:
    type: face.subjects
    in: {model: source.model}
    params: {count: "${subjects}", seed: "${seed}", age_min: "${age_min}", age_max: "${age_max}"}
  capture:
    type: capture.synthesize
    in: {model: source.model, identities: captured_subjects.identities, ages: captured_subjects.ages}
    params: {seconds: "${seconds}", fps: "${capture_fps}", keyframe_interval: "${keyframe_interval}", gestures: "${gestures}",
             opening: "${opening}",
             seed: "${seed}", sessions: "${age_sessions}", session_years: "${session_years}"}
  ingest:
    type: capture.ingest
    in: {captures: capture.captures}
    params: {fps: 10}

  # --- bilinear model; one identity per subject, the expression per frame --
  model_subjects:
    type: face.subjects
    in: {model: source.model}
    params: {count: "${model_subjects}", seed: 1000}
  bilinear:
    type: bilinear.build
    in: {model: source.model, identities: model_subjects.identities}
    params: {k_id: 50, k_exp: "${expression_modes}", held_out: 6}
  fit_identity:
    type: bilinear.fit_identity
    in: {bilinear: bilinear.bilinear, frames: ingest.frames}
    params: {markers: "${fit_markers}", identity_frames: "${fit_identity_frames}"}
  fit:
    type: bilinear.fit
    foreach: frame
    in: {bilinear: bilinear.bilinear, frame: fit_identity.frames}
    params: {markers: "${fit_markers}"}
  fit_summary:
    type: metrics.gather
    in: {frames: fit.metrics}
    params: {stats: [mean, max], bare: mean}

  # --- wrinkle maps and the split -----------------------------------------
  maps:
    type: tensor.from_frame
    foreach: frame
    in: {frame: fit.frame, topology: ingest.topology}
    params: {size: "${map_size}"}
  map_summary:
    type: metrics.gather
    in: {frames: maps.metrics}
    params: {stats: [max], bare: rms}
  # Whole subjects out of the learning (none by default), then the captured
  # subjects' frames split into train and test blocks.
  subject_split:
    type: capture.split_subjects
    in: {frames: fit.frame, maps: maps.map}
    params: {held_out: "${held_out_subjects}"}
  split:
    type: seq.split
    in: {frames: subject_split.captured_frames}
    params: {test_fraction: 0.25, block: "${split_block}", seed: "${seed}"}
  split_maps:
    type: seq.split
    in: {frames: subject_split.captured_maps}
    params: {test_fraction: 0.25, block: "${split_block}", seed: "${seed}"}

  # --- pictures -------------------------------------------------------------
  examples:
    type: seq.slice
    in: {frames: fit.frame}
    params: {start: 4, step: 30}
  example_coarse:
    type: capture.frame_mesh
    foreach: frame
    in: {frame: examples.frames, topology: ingest.topology}
    params: {which: coarse}
  example_detailed:
    type: capture.frame_mesh
    foreach: frame
    in: {frame: examples.frames, topology: ingest.topology}
    params: {which: detailed}
  example_maps:
    type: seq.slice
    in: {frames: maps.map}
    params: {start: 4, step: 30}

  # The familiar expression wrinkles on one subject, one picture each.
  showcase_expressions:
    type: face.expression_set
    in: {model: source.model}
    params:
      expressions:
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
        - noseSneer_L=1+noseSneer_R=1
  showcase:
    type: face.wrinkles
    foreach: expression
    in: {model: source.model, expression: showcase_expressions.expressions}

outputs:
  fit_metrics: {from: fit_summary.metrics}
  fit_identity_metrics: {from: fit_identity.metrics}
  map_metrics: {from: map_summary.metrics}
  split_metrics: {from: split.metrics}
  subject_split_metrics: {from: subject_split.metrics}
  bilinear_metrics: {from: bilinear.metrics}
  renders_coarse: {from: example_coarse.mesh, picture: true}
  renders_detailed: {from: example_detailed.mesh, picture: true}
  renders_displacement: {from: example_coarse.mesh, picture: {property: displacement}}
  renders_expression_wrinkles: {from: showcase.detailed, picture: true}
  wrinkle_maps: example_maps.frames
  train_maps: split_maps.train
  test_maps: split_maps.test
  # What lib/learn.yaml connects to, beyond the above (not written when this file runs).
  model: {from: source.model, export: false}
  captured_subjects: {from: captured_subjects.identities, export: false}
  captured_ages: {from: captured_subjects.ages, export: false}
  bilinear: {from: bilinear.bilinear, export: false}
  topology: {from: ingest.topology, export: false}
  split: {from: split, export: false}                  # .train, .test: the fitted frames
  held_out_frames: {from: subject_split.held_out_frames, export: false}   # the held-out subjects' fitted frames
  held_out_maps: {from: subject_split.held_out_maps, export: false}       # and their maps
