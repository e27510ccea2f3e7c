#pragma once
// A linear face model, as every face-model source produces it: a neutral
// mesh with UVs, identity modes and named expression deltas (all as stacked
// per-vertex xyz columns, 3·V rows), landmark vertex indices and units.
// Plain Eigen/OpenMesh; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct FaceModel {
  std::string name;               // e.g. "procedural", "ict-facekit"
  std::string units = "cm";
  TriMesh neutral;                // topology, per-corner UVs, neutral positions
  Eigen::MatrixXd identity_modes;     // 3V × K; face = neutral + modes · w
  std::vector<std::string> identity_names;
  Eigen::MatrixXd expression_deltas;  // 3V × E; expression shape − neutral
  std::vector<std::string> expression_names;
  std::vector<int> landmarks;     // 68 iBUG-convention vertex indices (-1: the source has no such point), or empty
  // Spread of identity weights the source considers plausible (standard
  // deviation of one weight), used when sampling random subjects.
  double identity_sigma = 1.0;

  size_t n_vertices() const { return neutral.n_vertices(); }
  int n_identity_modes() const { return int(identity_modes.cols()); }
  int n_expressions() const { return int(expression_deltas.cols()); }
  // Index of a named expression, or -1.
  int expression_index(const std::string& expression) const;
  // Throws std::invalid_argument when sizes disagree or values are not finite.
  void check() const;
};

// Expression weights from "name=weight" (or "name", weight 1) entries; an
// unknown name throws std::invalid_argument listing the model's names.
Eigen::VectorXd expression_weights(const FaceModel& model, const std::vector<std::string>& specs);
// One expression written as a single entry: name=weight pairs joined by
// '+' ("browDown_L=1+browDown_R=0.5"); "neutral" is all zeros.
Eigen::VectorXd expression_from_entry(const FaceModel& model, const std::string& entry);

// A mesh's positions are V × 3 rows (base/geometry/mesh_arrays.h: positions_of);
// the modes above are stacked columns, and these functions convert.
void set_mesh_positions(TriMesh& mesh, const Eigen::MatrixX3d& positions);  // positions only (TriMesh stores no normals)
TriMesh mesh_with_positions(const TriMesh& topology, const Eigen::MatrixX3d& positions);

// The subject's neutral face: neutral + identity_modes · w_id (missing
// trailing weights are zero), V × 3.
Eigen::MatrixX3d identity_face(const FaceModel& model, const Eigen::VectorXd& w_id);

// A subject performing an expression, V × 3. With `retarget`, each vertex's
// expression delta is scaled by the subject's local size relative to the
// model's neutral (square root of the one-ring area ratio), so a larger face
// moves more: expressions then interact with identity, as real ones do.
Eigen::MatrixX3d expression_face(const FaceModel& model, const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp,
                                 bool retarget = true);

// Per-vertex one-ring area (a third of each incident triangle's area).
Eigen::VectorXd vertex_areas(const TriMesh& topology, const Eigen::MatrixX3d& positions);

}  // namespace furrow
