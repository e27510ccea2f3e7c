nodes:
  n: {type: map.noise, params: {size: "${env:FURROW_SURELY_UNSET_VAR}"}}
