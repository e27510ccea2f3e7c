nodes:
  n: {type: map.noise, foreach: z}
