# Face-model source for graphs/dataset.yaml: the embedded procedural face.
vars:
  ict_folder: ""
nodes:
  model:
    type: face.procedural
    params: {rows: 108}
