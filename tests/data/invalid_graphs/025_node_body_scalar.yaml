nodes:
  n: map.noise
