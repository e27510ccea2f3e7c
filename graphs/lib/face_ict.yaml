# Face-model source for graphs/dataset.yaml: ICT-FaceKit's FaceXModel folder
# (the full upstream clone or the face-region cut), given as ict_folder.
vars:
  ict_folder: !path ""   # from the including graph
nodes:
  model:
    type: face.ict
    params: {folder: "${ict_folder}", identities: 100}

outputs:
  model: model.model
