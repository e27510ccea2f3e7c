#include "nodes/registration/complete_landmarks.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace furrow {

LandmarkCompletion complete_landmarks(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                      const std::vector<int>& reference_landmarks, const Eigen::MatrixX3i& F,
                                      const Eigen::MatrixX3d& V, const std::vector<int>& given,
                                      const NonRigidIcpOptions& options) {
  if (given.size() != reference_landmarks.size())
    throw std::invalid_argument(fmt::format("complete_landmarks: {} landmarks given, the reference has {}", given.size(),
                                            reference_landmarks.size()));
  std::vector<std::pair<int, int>> pairs;
  for (size_t k = 0; k < given.size(); ++k) {
    if (given[k] >= V.rows()) throw std::invalid_argument(fmt::format("landmark {} is vertex {}, past the face's {}", k, given[k], V.rows()));
    if (given[k] >= 0 && reference_landmarks[k] >= 0) pairs.emplace_back(reference_landmarks[k], given[k]);
  }
  // Fewer cannot pin a face's pose and proportions (4 fix a similarity only).
  if (pairs.size() < 5)
    throw std::invalid_argument(fmt::format(
        "only {} landmarks are given where the reference has them too; at least 5 are needed to find the rest (e.g. the "
        "outer eye corners 36 and 45, the nose tip 30, the mouth corners 48 and 54)",
        pairs.size()));
  LandmarkCompletion out;
  const Registration r = register_nonrigid(reference_F, reference_V, F, V, pairs, options);
  out.registration = r.report;
  out.landmarks = given;
  out.residual.assign(given.size(), 0.0);
  out.found.assign(given.size(), false);
  for (size_t k = 0; k < given.size(); ++k) {
    if (given[k] >= 0 || reference_landmarks[k] < 0) continue;
    const Eigen::RowVector3d p = r.positions.row(reference_landmarks[k]);
    Eigen::Index nearest = 0;
    const double d2 = (V.rowwise() - p).rowwise().squaredNorm().minCoeff(&nearest);
    out.landmarks[k] = int(nearest);
    out.residual[k] = std::sqrt(d2);
    out.found[k] = true;
  }
  return out;
}

}  // namespace furrow
