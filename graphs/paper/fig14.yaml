# The paper's Fig. 14: faces beyond what the learning saw (identities 1, 3
# and 4.5 SD out, an age past the training's, an expression combination
# never captured), each with the WEN's novelty score and the error of its
# prediction against its truth — graphs/outliers.yaml, its figure outputs
# under the names of this index.
#
#   furrow run graphs/paper/fig14.yaml --out F14
#
# The learning vars are graphs/demo.yaml's: after `make demo` its models are
# reused and this takes about 12 s on 2 cores. F14/metrics.json: the novelty scores and errors (graphs/outliers.yaml's
# header says each); F14/renders_outliers_*: true and predicted rows.
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
include:
  outliers: ../outliers.yaml
outputs:
  metrics: {from: outliers.metrics}
  per_face: {from: outliers.per_face}
  renders_outliers_true: outliers.renders_outliers_true
  renders_outliers_predicted: outliers.renders_outliers_predicted
  maps_outliers_error: outliers.maps_outliers_error
