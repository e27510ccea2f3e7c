#include "nodes/stages/tensorize/normal_map.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow {

namespace {
// World length per unit of u and of v on each triangle (the columns of the
// Jacobian of the UV-to-surface map), for turning UV slopes into surface ones.
std::vector<Eigen::Vector2d> uv_scales(const TriMesh& mesh) {
  std::vector<Eigen::Vector2d> out(mesh.n_faces(), Eigen::Vector2d::Ones());
  for (auto f : mesh.faces()) {
    Eigen::Vector3d p[3];
    Eigen::Vector2d t[3];
    int k = 0;
    for (auto h : mesh.fh_range(f)) {
      const auto& x = mesh.point(mesh.to_vertex_handle(h));
      const auto& uv = mesh.texcoord2D(h);
      p[k] = Eigen::Vector3d(x[0], x[1], x[2]), t[k] = Eigen::Vector2d(uv[0], uv[1]);
      ++k;
    }
    Eigen::Matrix2d T;
    T.col(0) = t[1] - t[0], T.col(1) = t[2] - t[0];
    if (std::abs(T.determinant()) < 1e-14) continue;
    Eigen::Matrix<double, 3, 2> P;
    P.col(0) = p[1] - p[0], P.col(1) = p[2] - p[0];
    const Eigen::Matrix<double, 3, 2> J = P * T.inverse();  // d(position)/d(u, v)
    out[size_t(f.idx())] = Eigen::Vector2d(std::max(J.col(0).norm(), 1e-12), std::max(J.col(1).norm(), 1e-12));
  }
  return out;
}
}  // namespace

std::vector<float> tangent_normal_map(const TriMesh& mesh, const UvRaster& r, const std::vector<float>& h) {
  const int H = r.height, W = r.width;
  if (h.size() != size_t(H) * size_t(W)) throw std::invalid_argument("tangent_normal_map: the displacement map is not the raster's size");
  const auto scale = uv_scales(mesh);
  std::vector<float> out(size_t(H) * size_t(W) * 3);
  auto at = [&](int y, int x) { return double(h[size_t(std::clamp(y, 0, H - 1)) * size_t(W) + size_t(std::clamp(x, 0, W - 1))]); };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * size_t(W) + size_t(x);
      Eigen::Vector3d n(0, 0, 1);
      if (r.triangle[i] >= 0) {
        // Central differences; u grows with x, v with -y (row 0 is v = 1).
        const double dh_du = (at(y, x + 1) - at(y, x - 1)) * 0.5 * W, dh_dv = (at(y - 1, x) - at(y + 1, x)) * 0.5 * H;
        const Eigen::Vector2d s = scale[size_t(r.triangle[i])];
        n = Eigen::Vector3d(-dh_du / s.x(), -dh_dv / s.y(), 1).normalized();
      }
      for (int c = 0; c < 3; ++c) out[3 * i + size_t(c)] = float(0.5 * (n[c] + 1));
    }
  return out;
}

}  // namespace furrow
