# A target face for graphs/lib/wrinkle_target.yaml: MediaPipe's canonical
# face (468 vertices, eyes and mouth closed over) from mediapipe_file
# (relative to graphs/lib), as lib/target_mesh.yaml makes any bare mesh a
# target: it borrows the procedural face's expressions by Eq. 11 from a
# procedural face of `rows` rows and `identity`. Markers: the 18 of the
# iBUG 68 points that MediaPipe's numbering has (brows, nose, eye and mouth
# corners, lips, chin); -1 where it has none.
vars:
  rows: 108
  identity: [0.9, -0.6, 0.4, 0.7, -0.3, 0.5]
  keyframes: [neutral]
  transition: 0
  hold: 1
  fps: 30
  mediapipe_file: !path ""   # from the including graph
include:
  mesh:
    file: target_mesh.yaml
    vars:
      target_mesh: "${mediapipe_file}"
      target_name: mediapipe-canonical
      #                  0    1   2   3   4   5   6   7   8   9  10  11  12  13  14  15  16
      target_landmarks: [-1, -1, -1, -1, -1, -1, -1, -1, 152, -1, -1, -1, -1, -1, -1, -1, -1,
      #                 17  18  19  20   21   22  23  24  25   26
                        70, -1, -1, -1, 107, 336, -1, -1, -1, 300,
      #                  27  28  29 30  31  32 33  34  35
                        168, -1, -1, 1, -1, -1, 2, -1, -1,
      #                 36  37  38   39   40  41   42  43  44   45  46  47
                        33, -1, -1, 133, -1, -1, 362, -1, -1, 263, -1, -1,
      #                 48  49  50 51  52  53   54  55  56  57  58  59  60  61  62  63  64  65  66  67
                        61, -1, -1, 0, -1, -1, 291, -1, -1, 17, -1, -1, -1, -1, 13, -1, -1, -1, 14, -1]

outputs:   # what every target file gives lib/wrinkle_target.yaml
  model: mesh.model
  neutral: mesh.neutral
  pieces: mesh.pieces
  faces: mesh.faces
  expression_metrics: mesh.expression_metrics
  expressions: mesh.expressions
  landmarks: mesh.landmarks           # the other 50 found (.landmarks, .residual, .marked)
  landmark_render: mesh.landmark_render
  donor_registration: mesh.donor_registration   # the procedural donor registered onto the face (its markers' RMS)
