#include "nodes/stages/transfer/deformation_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace furrow {

namespace {
Eigen::Vector3d extent(const Eigen::MatrixX3d& V) {
  if (V.rows() == 0) return Eigen::Vector3d::Zero();
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).transpose();
}
Eigen::Vector3d normal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index t) {
  const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  return (b - a).cross(c - a);
}
}  // namespace

DeformationCheck check_deformation(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& before, const Eigen::MatrixX3d& after,
                                   double size) {
  if (before.rows() != after.rows())
    throw std::invalid_argument(fmt::format("check_deformation: {} vertices before, {} after", before.rows(), after.rows()));
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= before.rows()))
    throw std::invalid_argument("check_deformation: a triangle names a vertex out of range");
  DeformationCheck c;
  c.extent_before = extent(before), c.extent_after = extent(after);
  c.size = size > 0 ? size : c.extent_before.norm();
  size_t flipped = 0, counted = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d n0 = normal(before, F, t), n1 = normal(after, F, t);
    if (n0.squaredNorm() == 0) continue;  // degenerate to begin with
    ++counted;
    flipped += n0.dot(n1) < 0;
  }
  c.flipped = counted ? double(flipped) / double(counted) : 0.0;
  if (before.rows() && c.size > 0) {
    const Eigen::VectorXd motion = (after - before).rowwise().norm() / c.size;
    c.max_motion = motion.maxCoeff();
    c.rms_motion = std::sqrt(motion.squaredNorm() / double(motion.size()));
    c.moved_far = (motion.array() > 0.1).cast<double>().mean();
  }
  return c;
}

DeformationVerdict judge(const DeformationCheck& c, const DeformationLimits& L, const DeformationCheck& driving) {
  const double expected_motion = driving.max_motion;
  DeformationVerdict v;
  std::vector<std::string> problems;
  bool fails = false;
  auto note = [&](bool warn, bool fail, const std::string& what) {
    if (!warn && !fail) return;
    problems.push_back(what);
    fails |= fail;
  };
  note(c.flipped > L.flipped_warn, c.flipped > L.flipped_fail, fmt::format("{:.1f}% of the triangles flip", 100 * c.flipped));
  double worst = 1;
  for (int k = 0; k < 3; ++k) {
    if (c.extent_before[k] <= 0) continue;
    const double r = c.extent_after[k] / c.extent_before[k];
    worst = std::max(worst, std::max(r, 1 / std::max(r, 1e-12)));
  }
  note(worst > L.extent_warn, worst > L.extent_fail,
       fmt::format("the bounding box goes from {:.3g} × {:.3g} × {:.3g} to {:.3g} × {:.3g} × {:.3g}", c.extent_before[0],
                   c.extent_before[1], c.extent_before[2], c.extent_after[0], c.extent_after[1], c.extent_after[2]));
  const double allowed = expected_motion + L.motion_slack;
  note(c.max_motion > L.motion_warn * allowed, c.max_motion > L.motion_fail * allowed,
       fmt::format("vertices move up to {:.0f}% of the face's size ({:.0f}% of them more than 10%), where the "
                   "driving shape moves up to {:.0f}%",
                   100 * c.max_motion, 100 * c.moved_far, 100 * expected_motion));
  const double rms_allowed = driving.rms_motion + L.rms_slack;
  note(c.rms_motion > L.rms_warn * rms_allowed, c.rms_motion > L.rms_fail * rms_allowed,
       fmt::format("the RMS motion is {:.1f}% of the face's size where the driving shape's is {:.1f}% (parts move that "
                   "should stay: beyond the face?)",
                   100 * c.rms_motion, 100 * driving.rms_motion));
  if (problems.empty()) return v;
  v.fails = fails;
  v.message = problems[0];
  for (size_t i = 1; i < problems.size(); ++i) v.message += "; " + problems[i];
  return v;
}

}  // namespace furrow
