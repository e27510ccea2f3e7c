nodes:
  t: {type: seq.range, params: {count: 4}}
  m: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 96}}
  v: {type: vae.train, in: {maps: m.map}}
