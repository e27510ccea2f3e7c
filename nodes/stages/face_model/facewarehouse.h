#pragma once
// FaceWarehouse per-tester blendshapes as a face model. A tester's
// Blendshape/shape.bs holds int32 shape count S, int32 vertex count V, int32
// face count, then (S+1)·V·3 float32 positions, the neutral first. The
// topology (and UVs) come from one of its OBJs. With several testers, the
// identity modes are each tester's neutral minus the first tester's, and the
// expression deltas are the testers' mean deltas.
#include <filesystem>

#include "nodes/stages/face_model/face_model.h"

namespace furrow {

struct BlendshapeFile {
  int vertices = 0, faces = 0;
  std::vector<Eigen::MatrixX3d> shapes;  // neutral first; V × 3 each
};
BlendshapeFile read_facewarehouse_bs(const std::filesystem::path& file);
void write_facewarehouse_bs(const std::filesystem::path& file, const BlendshapeFile& bs);

struct FaceWarehouseOptions {
  std::vector<std::filesystem::path> testers;  // Tester_k folders (each with Blendshape/shape.bs)
  std::filesystem::path topology_obj;          // an OBJ with the same vertex order, for faces and UVs
  std::vector<int> landmarks;                  // optional marker vertex indices
  std::string units = "FaceWarehouse units";
};

FaceModel load_facewarehouse(const FaceWarehouseOptions& options);

}  // namespace furrow
