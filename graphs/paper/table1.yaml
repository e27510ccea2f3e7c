# The paper's Table 1: the VAE and the WEN trained with the edge-aware loss
# (Eq. 8) and with plain L1 (Eq. 7), everything else equal, scored on the
# test split per texel (mean, SD, median, x1e-3 cm) and at the vertices
# (kept depth, RMS) -- graphs/ablation-loss.yaml at the demo's learning vars,
# so that after `make demo` the edge variant is the demo's own models and
# only the L1 one trains. graphs/ablation-loss.yaml has the larger learning
# (48 people, VAE 20 epochs, WEN 2,000); graphs/paper/sec6.yaml (with
# graphs/paper.yaml) the paper's settings.
#
#   furrow run graphs/paper/table1.yaml --out T1
#
# About 2 minutes on 2 cores after `make demo` (1 min 57 s measured,
# nothing else running: the L1 variant's VAE 79 s and WEN 29 s); cold, the
# demo's learning twice over. T1/sweep.md: one row per loss; T1/metrics.json: vae_edge_mean,
# vae_edge_sd, vae_edge_median, wen_..., edge_vae_vertex_kept, ... (as
# graphs/ablation-loss.yaml writes them), with @loss=... per variant.
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  loss: edge
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1

include:
  table:
    file: ../ablation-loss.yaml
    vars: {subjects: "${subjects}", seconds: "${seconds}", held_out_subjects: "${held_out_subjects}",
           model_subjects: "${model_subjects}", expression_modes: 25, map_size: "${map_size}", loss: "${loss}",
           vae_epochs: "${vae_epochs}", wen_epochs: "${wen_epochs}", seed: "${seed}"}

sweep:
  grid: {loss: [edge, l1]}

outputs:
  vae: {from: table.vae}
  wen: {from: table.wen}
  baseline: {from: table.baseline}
  vertex: {from: table.vertex}
  table1: table.table1
  vae_history: {from: table.vae_history, file: training/vae}
  error_maps: table.error_maps
  predicted_maps: table.predicted_maps
  true_maps: table.true_maps
