# The learning pipeline of the paper (section 5) on the embedded default data:
# dataset (graphs/dataset.yaml) -> VAE -> WEN -> Table 1 on the test split,
# with pictures. Its learning vars are graphs/demo.yaml's, so it learns the
# models the demo, transfer, animate and the figure graphs use: after `make
# demo` only the evaluation and pictures run (seconds); cold, about 6 minutes
# on 2 cores. Larger learning is a --set away (a separate cache entry):
#
#   furrow run graphs/train.yaml --out T
#   furrow run graphs/train.yaml --out T --set loss=l1 map_size=256
#   furrow run graphs/train.yaml --out T --set subjects=48 held_out_subjects=8 vae_epochs=20 wen_epochs=2000
#
# graphs/paper.yaml has the paper's full settings; graphs/ablation-loss.yaml
# sweeps the loss (Table 1).
vars:
  face: procedural          # procedural | ict
  ict_folder: !path ../../shared/data/ict-facekit-face   # beside the project
  # The demo's learning (graphs/demo.yaml): tests/test_cli.cpp checks that the keys agree.
  subjects: 24              # captured subjects, 6 s each at 10 fps; the last 4 never reach the learning
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40        # identities in the bilinear model's data tensor
  map_size: 128             # wrinkle maps are map_size x map_size
  loss: edge                # edge (Eq. 8) | l1 (Eq. 7)
  vae_epochs: 10
  vae_ranks: 1              # processes that train the VAE together (docs/cluster.md, Training on several processes)
  wen_ranks: 1
  wen_epochs: 1000
  seed: 1

include:
  learn:
    file: lib/learn.yaml

outputs:
  data_metrics: {from: learn.split_metrics}
  vae_training: {from: learn.vae.metrics}
  wen_training: {from: learn.wen.metrics}
  vae_error: {from: learn.eval.vae_metrics, metrics_prefix: vae_}
  wen_error: {from: learn.eval.wen_metrics, metrics_prefix: wen_}
  baseline_error: {from: learn.eval.baseline_metrics, metrics_prefix: zero_map_}
  vertex_error: {from: learn.eval.vertex_metrics}
  # The same on the subjects the learning never saw (identity generalization).
  unseen_vertex_error: {from: learn.eval_unseen.vertex_metrics, metrics_prefix: unseen_}
  subject_split: {from: learn.subject_split_metrics}
  table1: learn.eval.table
  vae_model: learn.vae.model
  wen_model: learn.wen.model
  vae_history: {from: learn.vae.history, file: training/vae}   # loss per epoch: the run page's curves
  wen_history: {from: learn.wen.history, file: training/wen}
  error_maps: learn.example_errors
  predicted_maps: learn.example_predictions
  true_maps: learn.example_truth
  renders_true: learn.renders_true
  renders_predicted: learn.renders_predicted
  renders_samples: learn.renders_samples
  renders_interpolation: learn.renders_interpolation
  interpolation_maps: learn.interpolation_maps
