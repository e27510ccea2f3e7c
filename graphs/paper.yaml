# The paper's full settings (section 5.1): 1024 x 1024 wrinkle maps, VAE 50
# epochs at batch 6 (Adam 1e-4), WEN 75 epochs at batch 12 (Adam 1e-3), a
# 128-d latent, 50 identity and 25 expression components. On a 2-core CPU
# this takes days; it is here for machines with the time.
#
#   furrow run graphs/paper.yaml --out P --jobs 16
vars:
  face: procedural
  ict_folder: !path ../../shared/data/ict-facekit-face   # beside the project
  subjects: 50              # the paper: 50 individuals
  seconds: 60
  held_out_subjects: 5      # a tenth of them, for the faces-never-seen measure (Fig. 14)
  model_subjects: 150       # FaceWarehouse: 150 subjects
  map_size: 1024
  loss: edge
  seed: 1
  # Processes that train together (--set vae_ranks=3, or more with a larger
  # vae_batch; with --executor slurm, that many tasks): docs/cluster.md has a
  # plan for these settings on N nodes.
  vae_ranks: 1
  wen_ranks: 1

include:
  learn:
    file: lib/learn.yaml
    vars:
      map_encoding: linear    # Eq. 7/8 on the displacement values themselves
      vae_linear_path: false  # the paper's network alone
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
      wen_identity_noise: 0    # the paper's plain regression

outputs:
  vae_error: {from: learn.eval.vae_metrics, metrics_prefix: vae_}
  wen_error: {from: learn.eval.wen_metrics, metrics_prefix: wen_}
  vertex_error: {from: learn.eval.vertex_metrics}
  table1: learn.eval.table
  vae_model: learn.vae.model
  wen_model: learn.wen.model
  error_maps: learn.example_errors
  renders_true: learn.renders_true
  renders_predicted: learn.renders_predicted
