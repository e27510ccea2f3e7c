#include "nodes/stages/transfer/wrinkle_sequence.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "base/geometry/vertex_normals.h"

namespace furrow {

WrinkleSequence::WrinkleSequence(const WrinkleTransfer& transfer, Eigen::MatrixX3i target_F, Eigen::Index target_vertices,
                                 double lambda)
    : transfer_(transfer), target_F_(std::move(target_F)), target_vertices_(target_vertices), lambda_(lambda) {}

void WrinkleSequence::set_gain(Eigen::VectorXd gain) {
  if (gain.size() && gain.size() != target_vertices_)
    throw std::invalid_argument(fmt::format("a wrinkle gain for {} vertices, the target has {}", gain.size(), target_vertices_));
  gain_ = std::move(gain);
}

WrinkledFrame WrinkleSequence::next(const Eigen::MatrixX3d& Te, const Eigen::MatrixX3d& coarse, const Eigen::MatrixX3d& wrinkled) {
  if (Te.rows() != target_vertices_)
    throw std::invalid_argument(fmt::format("target frame {} has {} vertices, target_neutral {}", frames_, Te.rows(), target_vertices_));
  WrinkledFrame out;
  if (jitter_sigma_ > 0) {
    const std::vector<SurfacePoint> anchors = transfer_.jittered_anchors(jitter_sigma_, jitter_seed_ + frames_);
    out.positions = transfer_.frame(Te, coarse, wrinkled, previous_, lambda_, &previous_, &anchors);
    out.reference = transfer_.reference_wrinkle(coarse, wrinkled, &anchors);
  } else {
    out.positions = transfer_.frame(Te, coarse, wrinkled, previous_, lambda_, &previous_);
    out.reference = transfer_.reference_wrinkle(coarse, wrinkled);
  }
  // Along the target frame's normals: what the renders show and the jitter measures.
  const Eigen::MatrixX3d n = vertex_normals(target_F_, Te);
  out.displacement = ((out.positions - Te).array() * n.array()).rowwise().sum();
  comparison_ += transfer_.compare_on_reference(out.displacement, coarse, wrinkled);
  if (gain_.size()) {
    out.positions = Te + gain_.asDiagonal() * (out.positions - Te);
    out.displacement = out.displacement.cwiseProduct(gain_);
  }
  if (frames_) jitter_sum_ += std::sqrt((out.displacement - last_).squaredNorm() / double(out.displacement.size()));
  last_ = out.displacement;
  ++frames_;
  return out;
}

}  // namespace furrow
