#pragma once
// The benchmarks' target faces: procedural faces of about 500, 10k and 30k
// vertices (31, 138 and 240 grid rows) with an identity of their own,
// neutral and performing one expression, and the landmark pairs that tie
// them to the reference.
#include <cmath>
#include <utility>
#include <vector>

#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "base/geometry/mesh_arrays.h"

namespace furrow::bench {

inline const int kTargetRows[] = {31, 138, 240};


struct Target {
  FaceModel model;
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d neutral, expression;
  std::vector<std::pair<int, int>> to_reference;  // (target vertex, reference vertex)
};

inline Target make_target(int rows, const FaceModel& reference, const Eigen::VectorXd& w_exp) {
  Target t;
  t.model = make_procedural_face({rows});
  t.F = triangles_of(t.model.neutral);
  Eigen::VectorXd w_id = Eigen::VectorXd::Zero(t.model.n_identity_modes());
  for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = 0.5 * std::sin(double(k));
  t.neutral = identity_face(t.model, w_id);
  t.expression = expression_face(t.model, w_id, w_exp);
  for (size_t k = 0; k < reference.landmarks.size(); ++k) t.to_reference.push_back({t.model.landmarks[k], reference.landmarks[k]});
  return t;
}

}  // namespace furrow::bench
