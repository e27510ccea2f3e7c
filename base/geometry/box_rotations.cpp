#include "base/geometry/box_rotations.h"

namespace furrow {

const std::vector<Eigen::Matrix3d>& box_rotations() {
  static const std::vector<Eigen::Matrix3d> all = [] {
    std::vector<Eigen::Matrix3d> out;
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& p : perms)
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
        for (int r = 0; r < 3; ++r) G(r, p[r]) = (signs >> r) & 1 ? -1 : 1;
        if (G.determinant() > 0) out.push_back(G);
      }
    return out;
  }();
  return all;
}

Eigen::Matrix3d nearest_box_rotation(const Eigen::Matrix3d& R) {
  const std::vector<Eigen::Matrix3d>& all = box_rotations();
  Eigen::Matrix3d best = all.front();
  double best_trace = -1e300;
  for (const Eigen::Matrix3d& G : all)
    if (const double t = (G.transpose() * R).trace(); t > best_trace) best_trace = t, best = G;
  return best;
}

}  // namespace furrow
