# The generator's wrinkles held against real captured detail (issue 31;
# docs/wrinkle-model.md has the real figures and how they were calibrated):
# one subject of the procedural face at an age, at rest and in the demo's
# four expressions, measured as captured detail is (wrinkles.realism: a
# frontal grid of the mean face at 1 mm per texel, band-passed, per region).
#
#   furrow run graphs/realism.yaml --out R                   # the model's mean face, age 30
#   furrow run graphs/realism.yaml --out R --set spread=1 --set subject=3 --set age=70
#
# R/metrics.json: rest_face_rms_mm (static detail), raise_forehead_spacing_mm,
# raise_forehead_regularity, frown_glabella_rms_mm, smile_nasolabial_L_rms_mm, ...
# R/maps_wrinkles.png: the five displacement fields colour-mapped (+-0.3 mm).
# About 10 s on 2 cores.
vars:
  spread: 0       # 0: the model's mean face; 1: random subjects of the model's spread
  subject: 0      # which of the 8 random subjects (with spread 1)
  age: 30
  rows: 108

nodes:
  face:
    type: face.procedural
    params: {rows: "${rows}"}
  subjects:
    type: face.subjects
    in: {model: face.model}
    params: {count: 8, seed: 31, spread: "${spread}"}
  subject:
    type: matrix.row
    in: {matrix: subjects.identities}
    params: {row: "${subject}"}
  expressions:
    type: face.expression_set
    in: {model: face.model}
    params:
      expressions:
        - neutral
        - browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1
        - browDown_L=1+browDown_R=1
        - eyeSquint_L=1+eyeSquint_R=1+cheekSquint_L=1+cheekSquint_R=1
        - mouthSmile_L=1+mouthSmile_R=1
  wrinkles:
    type: face.wrinkles
    foreach: expression
    in: {model: face.model, identity: subject.vector, expression: expressions.expressions}
    params: {age: "${age}"}
  realism:
    type: wrinkles.realism
    in: {model: face.model, meshes: wrinkles.coarse}
    params: {labels: [rest, raise, frown, squint, smile]}

outputs:
  realism: realism.metrics
  maps_wrinkles: {from: wrinkles.coarse, picture: {property: displacement, range: 0.03}}
