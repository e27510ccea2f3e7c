#pragma once
// Similarity transforms (scale, rotation, translation) and the one that best
// maps one point set onto another (Umeyama 1991): how registration aligns a
// target to markers and how the bilinear fit aligns a face to the model.
// Plain Eigen.
//
//   Similarity s = umeyama(src, dst);     // points as columns, 3 × N
//   Eigen::Vector3d q = s.apply(p);       // s·R·p + t
#include <Eigen/Dense>

namespace furrow {

struct Similarity {
  double scale = 1;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * rotation * p + translation; }
};

// The similarity minimising Σ‖s·R·src_i + t − dst_i‖², never a reflection;
// `with_scale` false fixes s = 1. Throws std::invalid_argument with fewer
// than 3 pairs or unequal counts.
Similarity umeyama(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool with_scale = true);

}  // namespace furrow
