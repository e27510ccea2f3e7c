#pragma once
// ICT-FaceKit's FaceXModel folder as a face model: the neutral mesh, the
// identity modes (identityNNN.obj − neutral), the expression deltas
// (shape.obj − neutral) and the 68 landmarks of vertex_indices.json. Accepts
// the full upstream OBJs (26,719 vertices; the face region, the first 9,409,
// is kept) and the face-region cuts alike. Units: cm.
#include <filesystem>

#include "nodes/stages/face_model/face_model.h"

namespace furrow {

struct IctOptions {
  int identities = 100;                  // how many identityNNN.obj to read (fewer is faster)
  std::vector<std::string> expressions;  // empty: the `expressions` list of vertex_indices.json
  size_t face_region_vertices = 9409;    // 0: keep every vertex
};

// Throws MeshReadError / std::runtime_error naming the file that is missing or wrong.
FaceModel load_ict_facekit(const std::filesystem::path& folder, const IctOptions& options = {});

}  // namespace furrow
