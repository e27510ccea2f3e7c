# Face-model source for graphs/dataset.yaml: the embedded procedural face.
nodes:
  model:
    type: face.procedural
    params: {rows: 108}

outputs:
  model: model.model
