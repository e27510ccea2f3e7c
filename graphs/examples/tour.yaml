# A tour of the graph format, on real nodes (runs in seconds):
#  vars      size, frame count and seed, each overridable with --set
#  include   the animated-noise sub-graph under the prefix gen/, through its
#            interface (its outputs:, here gen.frames); its vars inherited by name
#  foreach   per-frame blur (plugin node map.blur), detail extraction and statistics
#  sweep     two blur widths; the noise frames upstream are computed once for both
#  plugin    map.blur, map.diff and map.stats come from the mapops plugin
vars:
  size: 96
  frames: 48
  seed: 7

include:
  gen: lib/animated_noise.yaml

nodes:
  smooth:
    type: map.blur
    foreach: map
    in: {map: gen.frames}
    params: {sigma: 2.0}
  detail:
    type: map.diff
    foreach: [a, b]
    in: {a: gen.frames, b: smooth.map}
  detail_stats:
    type: map.stats
    foreach: map
    in: {map: detail.map}
    params: {absolute: true}
  summary:
    type: metrics.gather
    in: {frames: detail_stats.metrics}
    params: {stats: [mean, max]}
  first_frames:
    type: seq.slice
    in: {frames: detail.map}
    params: {stop: 4}

outputs:
  summary: {from: summary.metrics, metrics_prefix: "detail_"}
  detail: first_frames.frames

sweep:
  grid:
    smooth.sigma: [1.0, 4.0]
