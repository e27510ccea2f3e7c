// SurfaceLocator and friends: nanoflann's k-d tree over the vertices, the
// six nearest vertices' triangles searched exactly.
#include "base/geometry/surface_locator.h"

#include <fmt/format.h>

#include <array>
#include <limits>
#include <map>
#include <nanoflann.hpp>

namespace furrow {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

Eigen::Vector3d barycentric_of(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1, 0, 0};
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1 - v - w, v, w};
}

}  // namespace

struct SurfaceLocator::Impl {
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixX3d, 3, nanoflann::metric_L2_Simple>;
  Impl(const Eigen::MatrixX3i& F_, const Eigen::MatrixX3d& V_) : F(F_), V(V_), tree(3, std::cref(V), 16) {}
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
  Tree tree;
  std::vector<std::vector<int>> incident;
  std::vector<uint8_t> border;        // per vertex: on a border edge
  std::vector<uint8_t> border_edges;  // per triangle: bit k for edge (corner k, corner k+1) on the border
  SurfacePoint search(const Eigen::Vector3d& p, const Eigen::Vector3d* normal, double min_cos) const;
};

SurfaceLocator::SurfaceLocator(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) : impl_(std::make_unique<Impl>(F, V)) {
  Impl& m = *impl_;
  if (F.rows() == 0 || V.rows() == 0) throw std::invalid_argument("surface locator: the mesh is empty");
  m.tree.index->buildIndex();
  m.incident.resize(size_t(V.rows()));
  m.border.assign(size_t(V.rows()), 0);
  m.border_edges.assign(size_t(F.rows()), 0);
  std::map<std::pair<int, int>, int> edges;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (F(t, k) < 0 || F(t, k) >= V.rows())
        throw std::invalid_argument(fmt::format("surface locator: triangle {} names vertex {}, the mesh has {}", t, F(t, k), V.rows()));
      m.incident[size_t(F(t, k))].push_back(int(t));
      int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  for (auto& [e, n] : edges)
    if (n == 1) m.border[size_t(e.first)] = m.border[size_t(e.second)] = 1;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      if (edges[{a, b}] == 1) m.border_edges[size_t(t)] |= uint8_t(1u << k);
    }
}

SurfaceLocator::~SurfaceLocator() = default;

SurfacePoint SurfaceLocator::closest(const Eigen::Vector3d& p) const { return impl_->search(p, nullptr, 0); }

SurfacePoint SurfaceLocator::closest_compatible(const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double min_cos) const {
  return impl_->search(p, &normal, min_cos);
}

bool SurfaceLocator::touches_border(const SurfacePoint& s) const {
  const Impl& m = *impl_;
  if (s.beyond_border) return true;
  if (!s.found()) return false;
  for (int k = 0; k < 3; ++k)
    if (m.border[size_t(m.F(s.triangle, k))]) return true;
  return false;
}

SurfacePoint SurfaceLocator::Impl::search(const Eigen::Vector3d& p, const Eigen::Vector3d* want_normal, double min_cos) const {
  constexpr size_t k = 6;
  std::array<Eigen::Index, k> idx;
  std::array<double, k> d2;
  const size_t found = tree.index->knnSearch(p.data(), k, idx.data(), d2.data());
  SurfacePoint best;
  if (!want_normal) best.point = V.row(idx[0]).transpose();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < found; ++i)
    for (int t : incident[size_t(idx[i])]) {
      const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      if (want_normal && !(n.dot(*want_normal) >= min_cos)) continue;
      const Eigen::Vector3d q = closest_point_on_triangle(p, a, b, c);
      const double d = (q - p).squaredNorm();
      if (d < best_d) best_d = d, best.point = q, best.triangle = t, best.normal = n, best.barycentric = barycentric_of(q, a, b, c);
    }
  if (best.found()) {
    // On a border edge: the weight of the corner opposite it is zero. On a
    // border vertex: its weight is one.
    constexpr double tol = 1e-9;
    for (int e = 0; e < 3; ++e) {
      const bool on_edge = best.barycentric[(e + 2) % 3] <= tol, at_corner = best.barycentric[e] >= 1 - tol;
      if ((on_edge && (border_edges[size_t(best.triangle)] >> e & 1u)) || (at_corner && border[size_t(F(best.triangle, e))]))
        best.beyond_border = true;
    }
  }
  return best;
}

Eigen::Vector3d point_on(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& shape, const SurfacePoint& s) {
  return s.barycentric[0] * shape.row(F(s.triangle, 0)).transpose() + s.barycentric[1] * shape.row(F(s.triangle, 1)).transpose() +
         s.barycentric[2] * shape.row(F(s.triangle, 2)).transpose();
}

}  // namespace furrow
