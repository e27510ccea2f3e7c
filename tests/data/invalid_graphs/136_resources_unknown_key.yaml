# A node's resources take cpus, mem and time only.
nodes:
  n:
    type: map.noise
    params: {size: 8}
    resources: {cpus: 1, gpus: 1}
