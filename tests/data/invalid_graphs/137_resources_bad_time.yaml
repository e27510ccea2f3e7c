# A node's resources: time in Slurm's forms (90, 1:00:00, 2-00:00:00).
vars:
  limit: one hour
nodes:
  n:
    type: map.noise
    params: {size: 8}
    resources: {time: "${limit}"}
