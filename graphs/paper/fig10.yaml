# The paper's Fig. 10: wrinkles predicted for faces of other identities,
# never captured and captured, against their truths (procedural data:
# known), two faces of different identity with wrinkles of their own, one
# face over ages 20 to 80 — graphs/identities.yaml (issue 20's and 31's
# measures), its figure outputs under the names of this index.
#
#   furrow run graphs/paper/fig10.yaml --out F10
#
# The learning vars are graphs/demo.yaml's: after `make demo` its models are
# reused and this takes about 4 minutes on 2 cores (4 min 6 s measured). F10/metrics.json: identity_unseen_kept, identity_captured_kept,
# identity_pattern_correlation, identity_own_truth_closer,
# identity_unseen_pairs_apart, age_monotone, ... (graphs/identities.yaml's
# header says each); F10/renders_unseen_*: the faces, predicted and true.
vars:
  subjects: 24
  seconds: 6
  held_out_subjects: 4
  model_subjects: 40
  map_size: 128
  vae_epochs: 10
  wen_epochs: 1000
  seed: 1
  age: 35
include:
  identities: ../identities.yaml
outputs:
  metrics: {from: identities.metrics}
  renders_unseen_predicted: identities.renders_unseen_predicted
  renders_unseen_true: identities.renders_unseen_true
