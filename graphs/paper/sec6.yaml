# The paper's settings through section 6: the learning of section 5.1 as
# graphs/paper.yaml has it (1024 x 1024 wrinkle maps, VAE 50 epochs at batch
# 6 with Adam 1e-4, WEN 4 x 1024 for 75 epochs at batch 12 with Adam 1e-3,
# dropout 0.2, the displacement values themselves, 50 people of 60 s) and
# Table 1 on its test split, then section 6 on that learning: the reference
# given the target's expressions (6.1, Eq. 11, Fig. 5), their wrinkles
# synthesised (6.2, Eq. 12-13) and transferred onto the target (6.3, Eq. 14;
# the adaptive subdivision), and the animation with Eq. 15 (Fig. 9) --
# graphs/demo.yaml with these vars. The two includes learn one VAE and one
# WEN (the same keys: tests/test_cli.cpp checks it).
#
#   furrow run graphs/paper/sec6.yaml --out S6 --jobs 16
#
# Time: not run here; weeks on 2 cores. The data alone is 50 x 60 s x 10 fps
# = 30,000 frames, each a 1024^2 float map (4 MiB): 117 GiB of maps, more
# than this machine's disk holds. The paper's VAE at 1024^2 trains 0.5 maps/s
# on 2 cores (measured 2026-12-24, nothing else running: graphs/paper.yaml
# with --set subjects=3 seconds=1.2 held_out_subjects=1 model_subjects=5
# learn/vae.epochs=2; 72 s for 2 epochs of 18 maps), so about 20,000 training
# maps are 11 hours an epoch and its 50 epochs about 23 days; the WEN and
# section 6 are minutes beside that. What makes it fast is what the demo
# does: --set map_size=128 subjects=24 seconds=6 held_out_subjects=4
# model_subjects=40 (and the demo's learning vars: graphs/demo.yaml).
vars:
  face: procedural
  ict_folder: !path ../../../shared/data/ict-facekit-face   # beside the project
  subjects: 50              # the paper: 50 individuals
  seconds: 60
  held_out_subjects: 5
  model_subjects: 150       # FaceWarehouse: 150 subjects
  map_size: 1024
  loss: edge
  seed: 1
  map_encoding: linear      # Eq. 7/8 on the displacement values themselves
  vae_linear_path: false    # the paper's network alone
  vae_epochs: 50
  vae_batch: 6
  vae_learning_rate: 1e-4
  vae_dropout: 0.2
  kl_weight: 1
  kl_warmup: 0
  wen_epochs: 75
  wen_batch: 12
  wen_layers: 4
  wen_hidden: 1024
  wen_dropout: 0.2
  wen_identity_noise: 0     # the paper's plain regression

include:
  table1: ../paper.yaml
  section6:
    file: ../demo.yaml
    vars: {subjects: "${subjects}", seconds: "${seconds}", held_out_subjects: "${held_out_subjects}",
           model_subjects: "${model_subjects}", map_size: "${map_size}", vae_epochs: "${vae_epochs}",
           wen_epochs: "${wen_epochs}", seed: "${seed}"}

outputs:
  vae_error: {from: table1.vae_error}
  wen_error: {from: table1.wen_error}
  vertex_error: {from: table1.vertex_error}
  table1: table1.table1
  summary: {from: section6.summary}
  renders_reference_expressions_true: section6.renders_reference_expressions_true
  renders_reference_expressions_extended: section6.renders_reference_expressions_extended
  renders_reference_expressions_original: section6.renders_reference_expressions_original
  renders_target_coarse: section6.renders_target_coarse
  renders_target_wrinkled: section6.renders_target_wrinkled
  maps_target_wrinkled: section6.maps_target_wrinkled
  renders_target_true_wrinkles: section6.renders_target_true_wrinkles
  renders_animation: section6.renders_animation
  video: section6.video
  expressions: section6.expressions
  animation: section6.animation
