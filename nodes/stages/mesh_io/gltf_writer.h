#pragma once
// A triangle mesh with morph targets and a clip of their weights as a GLB
// (glTF 2.0, binary): what engines and DCC tools import as an animated face.
// An animation of meshes becomes one morph target per frame (its offset from
// the first) and a clip that plays them in turn (glb_of_frames); a rigged
// face keeps its named targets and any clip of them (write_glb).
// Vertices are split where their UVs differ (glTF has one UV per vertex);
// normals are written for the base and each target, so wrinkles shade.
//
//   GltfMorphMesh m{F, V, corner_uv};
//   m.morph_names = {"jawOpen"};  m.morph_deltas = {D};
//   m.clip_times = {0, 1};  m.clip_weights = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
//   std::string glb = write_glb(m, {.meshopt = true});
//
// Plain C++/Eigen on meshoptimizer and nlohmann-json; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace furrow {

struct GltfMorphMesh {
  Eigen::MatrixX3i F;                          // triangles
  Eigen::MatrixX3d V;                          // base positions
  Eigen::MatrixXd corner_uv;                   // F × 6 (u0 v0 u1 v1 u2 v2, v up as in OBJ), or empty
  std::vector<std::string> morph_names;        // extras.targetNames
  std::vector<Eigen::MatrixX3d> morph_deltas;  // per target, V rows: the offset at weight 1
  std::string clip_name = "animation";
  std::vector<double> clip_times;              // seconds, increasing (empty: no clip)
  Eigen::MatrixXd clip_weights;                // clip_times × morph targets, LINEAR between keys
  std::string mesh_name = "face";
};

struct GltfWriteOptions {
  bool meshopt = false;   // EXT_meshopt_compression on every buffer view (gltfpack's -c; three.js r122+ decodes it)
  bool normals = true;    // NORMAL for the base and each target
};

// Throws std::invalid_argument for arrays that disagree in size.
std::string write_glb(const GltfMorphMesh& mesh, const GltfWriteOptions& options = {});

// Frames of one topology (F, per-frame positions) as a mesh whose base is
// frames[0] and whose target k-1 is frames[k] - frames[0] (named frame_k),
// with a clip at `times` that shows frame k at times[k], linear between.
GltfMorphMesh morph_mesh_of_frames(const Eigen::MatrixX3i& F, const std::vector<Eigen::MatrixX3d>& frames,
                                   const std::vector<double>& times, const Eigen::MatrixXd& corner_uv = {});

}  // namespace furrow
