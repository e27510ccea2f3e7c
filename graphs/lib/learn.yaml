# The learning stages (paper section 5) on the dataset graph: VAE on the
# training maps, WEN from the fitted weights to the VAE's latents, Table 1 on
# the test split, and pictures: predicted against true wrinkles, sampled
# variations (Fig. 13), latent interpolation (Fig. 18). Included by
# graphs/train.yaml, graphs/ablation-loss.yaml and graphs/paper.yaml.
vars:
  face: procedural
  ict_folder: !path ""   # from the including graph
  subjects: 24
  seconds: 6             # per subject: a shuffled part of the capture script (every expression, both sides, gestures)
  keyframe_interval: 0.4
  split_block: 5         # test blocks of 0.5 s: another performance of the same expression trains
  model_subjects: 40
  expression_modes: 25
  map_size: 128
  seed: 1
  # The last subjects never reach the learning: eval_unseen measures what it
  # keeps on faces it never saw (eval, other performances of the subjects it saw).
  held_out_subjects: 4
  # Each person captured twice, 30 years apart (ages 35-65 ± 15: 20 to 80):
  # with one age per person, age is one more trait that tells the people
  # apart, and the WEN learned the person instead of the age (predicted RMS
  # 0.0078 -> 0.0084 cm over ages 20-80 where the truth went 0.0070 -> 0.0160).
  age_sessions: 2
  session_years: 30
  age_min: 35
  age_max: 65
  loss: edge             # edge (Eq. 8) | l1 (Eq. 7)
  # The knobs below left ~ (null) give vae.train's and wen.train's own
  # defaults (furrow describe vae.train), which are what these graphs train
  # with; set one (an include's vars:, --set vae_epochs=20) to change it.
  map_encoding: ~    # asinh (companded, see vae.train) | linear (the paper: the displacement values)
  # The paper's network plus a linear path started at the training maps'
  # principal components (vae.train's linear_path; paper.yaml: off).
  # Measured at 128² on 4 subjects x 12 s: the vertex-domain kept depth of
  # the VAE 0.13 -> 0.47 at 40 epochs, and 0.47 already at 10; on the
  # demo's 3 x 24 s, 0.81 at 15; on 3 x 36 s 0.87 at 10, 0.86 at 15.
  vae_linear_path: ~
  # Processes that train together, data-parallel (--set vae_ranks=2): here
  # child processes sharing --jobs, under --executor slurm the job's tasks.
  # The model changes with the count (batch norm over each rank's share):
  # another cache entry; docs/guide.md, Training on several processes.
  vae_ranks: ~
  wen_ranks: ~
  vae_epochs: ~
  vae_batch: ~
  vae_channels: ~
  # A CPU budget is a few thousand VAE steps where the paper had ~200,000.
  # Measured on the default data (128², 12 epochs): with the paper's lr
  # 1e-4, dropout 0.2 and KL weight 1 the posterior collapses onto the
  # prior and the VAE returns the mean map; so does KL weight 0.01 once the
  # fine detail is as small as real skin's. lr 1e-3, no dropout, KL weight
  # 1e-4 ramped in over 4 epochs keep the latent in use. With the linear
  # path the VAE starts at the principal components' reconstruction, and
  # 10 epochs keep as much depth as 40. graphs/paper.yaml sets the
  # paper's values.
  vae_learning_rate: ~
  vae_dropout: ~
  kl_weight: ~
  kl_warmup: ~
  # The WEN: the paper's 4 × 1024 layers with dropout 0.2 and batch 12
  # overshoot (measured on the demo's data: predicted wrinkles deeper than
  # the truth in the wrong places, RMS error above the zero map's, even on
  # the training frames); 3 × 256 without dropout at batch 32 fits and
  # generalizes (on 3 × 24 s: test kept depth 0.67, RMS error 0.0013 of
  # 0.0019 cm at 1,000 epochs, ~30 s; 2 × 256: 0.65, 4 × 256: 0.63,
  # 2 × 512: 0.69 with a larger error; on 3 × 36 s 0.76). A cosine schedule
  # or an ensemble (wen_schedule, wen_ensemble) lowers the error a little
  # and keeps less depth. graphs/paper.yaml sets the paper's.
  wen_epochs: ~
  wen_batch: ~
  wen_layers: ~
  wen_hidden: ~
  wen_dropout: ~
  # Noise on the identity inputs (wen.train's identity_noise, standardised
  # units): with 20 training people the network otherwise tells them apart by
  # directions of identity no new face shares. Measured on identities.yaml
  # (identities fitted on the whole face): 0.5 keeps captured faces' depth
  # 0.86 (0: 0.82), pattern correlation 0.82 (0.79), age ratio 0.81-0.94
  # (0.71-0.91); faces never captured 0.80 either way.
  wen_identity_noise: ~
  wen_schedule: ~
  wen_ensemble: ~

include:
  data:
    file: ../dataset.yaml
    vars:
      # Captured at the rate the learning ingests: the same training frames
      # as a 30 fps capture with every third kept (the script is a function
      # of time), at a third of the capture's cost (train.yaml: 191 s).
      capture_fps: 10

nodes:
  vae:
    type: vae.train
    in: {maps: data.train_maps}
    resources: {cpus: 2, mem: 4G}   # on a cluster (--executor slurm): its threads and memory
    params:
      loss: "${loss}"
      map_encoding: "${map_encoding}"
      linear_path: "${vae_linear_path}"
      epochs: "${vae_epochs}"
      batch: "${vae_batch}"
      base_channels: "${vae_channels}"
      learning_rate: "${vae_learning_rate}"
      dropout: "${vae_dropout}"
      kl_weight: "${kl_weight}"
      kl_warmup: "${kl_warmup}"
      seed: "${seed}"
      ranks: "${vae_ranks}"
  wen:
    type: wen.train
    in: {vae: vae.model, frames: data.split.train, maps: data.train_maps, calibration: data.split.test}   # novelty limits: <= 1% of the test split warns
    params: {epochs: "${wen_epochs}", batch: "${wen_batch}", layers: "${wen_layers}", hidden: "${wen_hidden}",
             dropout: "${wen_dropout}", schedule: "${wen_schedule}", ensemble: "${wen_ensemble}",
             identity_noise: "${wen_identity_noise}",
             seed: "${seed}", ranks: "${wen_ranks}"}
  eval:
    type: eval.wrinkles
    in: {vae: vae.model, wen: wen.model, maps: data.test_maps, frames: data.split.test, topology: data.topology}
  eval_unseen:
    type: eval.wrinkles
    in: {vae: vae.model, wen: wen.model, maps: data.held_out_maps, frames: data.held_out_frames, topology: data.topology}

  # --- predicted against true wrinkles on a few test frames ----------------
  example_frames:
    type: seq.slice
    in: {frames: data.split.test}
    params: {step: 10}
  example_predictions:
    type: seq.slice
    in: {frames: eval.wen_maps}
    params: {step: 10}
  example_truth:
    type: seq.slice
    in: {frames: data.test_maps}
    params: {step: 10}
  example_errors:
    type: seq.slice
    in: {frames: eval.wen_errors}
    params: {step: 10}
  example_coarse:
    type: capture.frame_mesh
    foreach: frame
    in: {frame: example_frames.frames, topology: data.topology}
    params: {which: coarse}
  example_true:
    type: capture.frame_mesh
    foreach: frame
    in: {frame: example_frames.frames, topology: data.topology}
    params: {which: detailed}
  example_predicted_coarse:
    type: tensor.to_mesh
    foreach: [mesh, map]
    in: {mesh: example_coarse.mesh, map: example_predictions.frames}
  example_predicted:
    type: mesh.displace
    foreach: mesh
    in: {mesh: example_predicted_coarse.mesh}

  # --- Fig. 13: plausible variations of one test face ------------------------
  sample_frame:
    type: seq.item
    in: {frames: data.split.test}
    params: {index: 5}
  samples:
    type: wen.sample
    in: {vae: vae.model, wen: wen.model, frame: sample_frame.item}
    params: {count: 5, sigma: 0.3, seed: "${seed}"}
  sample_coarse:
    type: capture.frame_mesh
    in: {frame: sample_frame.item, topology: data.topology}
    params: {which: coarse}
  sample_meshes:
    type: tensor.to_mesh
    foreach: map
    in: {mesh: sample_coarse.mesh, map: samples.maps}
  sample_detailed:
    type: mesh.displace
    foreach: mesh
    in: {mesh: sample_meshes.mesh}

  # --- Fig. 18: two identities x two expressions, interpolated in latent space
  interpolation:
    type: wen.interpolate
    in: {vae: vae.model, wen: wen.model, frames: data.split.train}
    # training frames of the first and the last subject; expressions of two frames a second apart
    params: {identity_frames: [0, -1], expression_frames: [3, 13], grid: 4}
  interpolation_meshes:
    type: tensor.to_mesh
    foreach: map
    in: {mesh: sample_coarse.mesh, map: interpolation.maps}
  interpolation_detailed:
    type: mesh.displace
    foreach: mesh
    in: {mesh: interpolation_meshes.mesh}

outputs:   # the interface of the learning, for the graphs that include this file
  # The dataset's, for the graphs that connect the learning to a face:
  model: data.model                   # the face model the data was captured on
  bilinear: data.bilinear             # the bilinear model fitted to it (Eq. 1-3)
  captured_subjects: data.captured_subjects
  topology: data.topology
  split: data.split                   # .train, .test: the fitted frames
  split_metrics: data.split_metrics
  subject_split_metrics: data.subject_split_metrics
  vae: vae                            # .model, .metrics
  wen: wen
  eval: eval                          # .vae_metrics, .wen_metrics, .baseline_metrics, .vertex_metrics, .table
  eval_unseen: eval_unseen            # the same on the held-out subjects' frames
  example_errors: example_errors.frames
  example_predictions: example_predictions.frames
  example_truth: example_truth.frames
  renders_true: {from: example_true.mesh, picture: true}
  renders_predicted: {from: example_predicted.mesh, picture: true}
  renders_samples: {from: sample_detailed.mesh, picture: true}
  renders_interpolation: {from: interpolation_detailed.mesh, picture: {width: 410, height: 512, columns: 4}}
  interpolation_maps: interpolation.maps
