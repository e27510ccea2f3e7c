# A node's resources: mem must be a size Slurm takes (500M, 4G).
nodes:
  n:
    type: map.noise
    params: {size: 8}
    resources: {cpus: 2, mem: 4 gigabytes}
