#pragma once
// The embedded default face model: a human face surface built as a smooth
// height field over its own UV square (features as sums of anisotropic bumps,
// eye and mouth openings cut as slits), so UVs are exact and the resolution
// is one parameter. Identity modes are derivatives of the surface with
// respect to 37 anatomical parameters (proportions, nose, jaw, cheeks, brow
// ridge, lips, chin...); 30 expression shapes in the spirit of ARKit/FACS are
// smooth tangential and normal displacement fields anchored at the features
// (a brow raise pulls the brow skin up under a fixed hairline and so
// compresses the forehead). 68 iBUG-convention landmarks. Units: cm.
// Deterministic; about 0.1 s at the default ~6k vertices.
#include "nodes/stages/face_model/face_model.h"

namespace furrow {

struct ProceduralFaceOptions {
  // Grid rows over the face height (21 cm); columns follow the 16 cm width.
  // 108 rows give about 6,100 vertices (FaceWarehouse scale).
  int rows = 108;
};

FaceModel make_procedural_face(const ProceduralFaceOptions& options = {});

}  // namespace furrow
