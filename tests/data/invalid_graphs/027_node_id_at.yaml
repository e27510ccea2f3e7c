nodes:
  a@b: {type: map.noise}
