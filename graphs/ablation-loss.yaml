# The paper's Table 1: the edge-aware loss (Eq. 8) against plain L1 (Eq. 7),
# for the VAE and the WEN, everything else equal. The dataset is computed
# once (its nodes are the same in both variants).
#
#   furrow run graphs/ablation-loss.yaml --out T
#
# T/metrics.json: vae_edge_mean, vae_edge_sd, vae_edge_median, vae_l1_..., and
# the same for wen_; at the vertices edge_tensor_roundtrip_kept,
# edge_vae_vertex_kept, edge_wen_vertex_kept (and _vertex_rms), l1_...; T/sweep.csv and T/sweep.md: the table, one row per loss;
# T/loss=edge/, T/loss=l1/: each variant's Table 1 rows, error and predicted maps.
vars:
  face: procedural
  ict_folder: !path ../../shared/data/ict-facekit-face   # beside the project
  subjects: 48              # many people, a few seconds each; the last 8 held out of the learning
  seconds: 6
  held_out_subjects: 8
  model_subjects: 40        # identities in the bilinear model's data tensor
  expression_modes: 100     # all of the model's expression components (procedural: 31)
  map_size: 128
  loss: edge
  vae_epochs: 20
  vae_ranks: 1              # processes that train the VAE together (docs/cluster.md, Training on several processes)
  wen_ranks: 1
  wen_epochs: 2000
  seed: 1

include:
  learn:
    file: lib/learn.yaml

sweep:
  grid: {loss: [edge, l1]}

outputs:
  vae: {from: learn.eval.vae_metrics, metrics_prefix: "vae_${loss}_"}
  wen: {from: learn.eval.wen_metrics, metrics_prefix: "wen_${loss}_"}
  baseline: {from: learn.eval.baseline_metrics, metrics_prefix: "zero_map_${loss}_"}
  vertex: {from: learn.eval.vertex_metrics, metrics_prefix: "${loss}_"}
  table1: learn.eval.table
  vae_history: {from: learn.vae.history, file: training/vae}   # loss per epoch, per variant
  error_maps: learn.example_errors
  predicted_maps: learn.example_predictions
  true_maps: learn.example_truth
  renders_predicted: learn.renders_predicted
