# A reusable sub-graph: an animated fractal-noise field, one map per frame.
# Include it with a prefix; size/frames/seed come from the including file's
# vars of those names (or its include's vars:). Its interface: frames.
vars:
  size: 64
  frames: 24
  seed: 1
nodes:
  times:
    type: seq.range
    params: {count: "${frames}", start: 0, step: 0.04, fps: 30}
  noise:
    type: map.noise
    foreach: z
    in: {z: times.values}
    params: {size: "${size}", feature_size: 20, octaves: 5, seed: "${seed}"}

outputs:
  frames: noise.map
