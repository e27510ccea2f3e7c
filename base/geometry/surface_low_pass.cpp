#include "base/geometry/surface_low_pass.h"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <stdexcept>
#include <vector>

namespace furrow {

struct SurfaceLowPass::Impl {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  Eigen::VectorXd mass;
  double length = 0;
};

SurfaceLowPass::SurfaceLowPass(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, double length) : impl_(std::make_unique<Impl>()) {
  if (!(length > 0)) throw std::invalid_argument(fmt::format("low-pass length {} is not positive", length));
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw std::invalid_argument(fmt::format("low-pass: a face names vertex {} of {}", F.maxCoeff(), V.rows()));
  const Eigen::Index n = V.rows();
  impl_->length = length;
  impl_->mass = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(size_t(F.rows()) * 12 + size_t(n));
  const double l2 = length * length;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d p[3] = {V.row(F(t, 0)).transpose(), V.row(F(t, 1)).transpose(), V.row(F(t, 2)).transpose()};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0)) continue;  // a degenerate triangle has no area to weigh and no angle to trust
    for (int k = 0; k < 3; ++k) impl_->mass[F(t, k)] += twice_area / 6;
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k weighs the opposite edge (i, j): cot / 2.
      const int i = F(t, (k + 1) % 3), j = F(t, (k + 2) % 3);
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      // An obtuse angle's negative weight is dropped: the filter then never
      // overshoots (an M-matrix), which the slivers of an adaptive
      // subdivision's red-green split would otherwise make it do, and a
      // displacement that wiggles there flips triangles.
      const double w = l2 * 0.5 * std::max(0.0, a.dot(b)) / twice_area;
      entries.emplace_back(i, j, -w), entries.emplace_back(j, i, -w);
      entries.emplace_back(i, i, w), entries.emplace_back(j, j, w);
    }
  }
  for (Eigen::Index v = 0; v < n; ++v) entries.emplace_back(v, v, impl_->mass[v] > 0 ? impl_->mass[v] : 1.0);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  impl_->solver.compute(A);
  if (impl_->solver.info() != Eigen::Success) throw std::invalid_argument("low-pass: the mesh's matrix is not positive definite");
  for (Eigen::Index v = 0; v < n; ++v)
    if (!(impl_->mass[v] > 0)) impl_->mass[v] = 1.0;  // a lone vertex: identity row
}

SurfaceLowPass::~SurfaceLowPass() = default;
SurfaceLowPass::SurfaceLowPass(SurfaceLowPass&&) noexcept = default;
SurfaceLowPass& SurfaceLowPass::operator=(SurfaceLowPass&&) noexcept = default;

Eigen::VectorXd SurfaceLowPass::apply(const Eigen::VectorXd& d) const {
  if (d.size() != impl_->mass.size())
    throw std::invalid_argument(fmt::format("low-pass: {} values for {} vertices", d.size(), impl_->mass.size()));
  return impl_->solver.solve(impl_->mass.cwiseProduct(d));
}

double SurfaceLowPass::length() const { return impl_->length; }
Eigen::Index SurfaceLowPass::size() const { return impl_->mass.size(); }

}  // namespace furrow
