nodes:
  n: {type: map.noise, params: {size: "1${zeros}"}}
