nodes:
  - {type: map.noise}
