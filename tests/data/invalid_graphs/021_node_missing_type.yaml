nodes:
  n: {params: {size: 8}}
