# A node's resources: cpus is a whole number from 1.
nodes:
  n:
    type: map.noise
    params: {size: 8}
    resources:
      cpus: 0
