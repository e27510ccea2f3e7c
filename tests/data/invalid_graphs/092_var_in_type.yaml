nodes:
  n: {type: "${kind}"}
