#include "nodes/stages/tensorize/uv_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace furrow {

size_t UvRaster::covered() const { return size_t(std::count(mask.begin(), mask.end(), uint8_t(1))); }

UvRaster rasterize_uv(const TriMesh& mesh, int H, int W, int padding) {
  if (!mesh.has_halfedge_texcoords2D()) throw std::invalid_argument("tensorize: the mesh has no UVs");
  if (H < 1 || W < 1 || H > 8192 || W > 8192)
    throw std::invalid_argument("tensorize: map size " + std::to_string(H) + "x" + std::to_string(W) + " is outside 1..8192");
  UvRaster r;
  r.height = H, r.width = W, r.padding = padding;
  r.triangle.assign(size_t(H) * size_t(W), -1);
  r.weights.assign(size_t(H) * size_t(W) * 3, 0.f);
  r.mask.assign(size_t(H) * size_t(W), 0);
  int t = 0;
  for (auto f : mesh.faces()) {
    Eigen::Vector2d uv[3];
    int k = 0;
    for (auto h : mesh.fh_range(f)) {
      auto tc = mesh.texcoord2D(h);
      // To texel space: x = u·W, y = (1 − v)·H.
      uv[k] = Eigen::Vector2d(tc[0] * W, (1 - tc[1]) * H);
      r.corner_vertex.push_back(mesh.to_vertex_handle(h).idx());
      ++k;
    }
    const Eigen::Vector2d &a = uv[0], &b = uv[1], &c = uv[2];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) > 1e-14) {
      const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
      const int x1 = std::min(W - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
      const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
      const int y1 = std::min(H - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
      const double eps = -1e-9;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
          const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
          const double w2 = 1 - w0 - w1;
          if (w0 < eps || w1 < eps || w2 < eps) continue;
          const size_t i = size_t(y) * size_t(W) + size_t(x);
          if (r.triangle[i] >= 0) continue;  // first triangle wins on shared edges
          r.triangle[i] = t;
          r.weights[3 * i] = float(w0), r.weights[3 * i + 1] = float(w1), r.weights[3 * i + 2] = float(w2);
          r.mask[i] = 1;
        }
    }
    ++t;
  }
  return r;
}

void pad_map(std::vector<float>& map, std::vector<uint8_t> filled, int height, int width, int rings) {
  // Each ring takes the mean of its already-filled 8-neighbours.
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<uint8_t> next = filled;
    std::vector<float> out = map;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = size_t(y) * size_t(width) + size_t(x);
        if (filled[i]) continue;
        double s = 0;
        int c = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int yy = y + dy, xx = x + dx;
            if (yy < 0 || xx < 0 || yy >= height || xx >= width) continue;
            const size_t j = size_t(yy) * size_t(width) + size_t(xx);
            if (filled[j]) s += map[j], ++c;
          }
        if (c) out[i] = float(s / c), next[i] = 1;
      }
    map.swap(out), filled.swap(next);
  }
}

std::vector<float> values_to_map(const UvRaster& r, const Eigen::VectorXd& values) {
  const size_t n = size_t(r.height) * size_t(r.width);
  std::vector<float> map(n, 0.f);
  for (size_t i = 0; i < n; ++i) {
    const int t = r.triangle[i];
    if (t < 0) continue;
    double v = 0;
    for (int k = 0; k < 3; ++k) {
      const int vi = r.corner_vertex[size_t(3 * t + k)];
      if (vi >= values.size()) throw std::invalid_argument("tensorize: fewer values than vertices");
      v += r.weights[3 * i + size_t(k)] * values[vi];
    }
    map[i] = float(v);
  }
  pad_map(map, r.mask, r.height, r.width, r.padding);
  return map;
}

BilinearStencil bilinear_stencil(double u, double v, int H, int W) {
  const double fx = u * W - 0.5, fy = (1 - v) * H - 0.5;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const double ax = fx - x0, ay = fy - y0;
  BilinearStencil s;
  const int xs[4] = {x0, x0 + 1, x0, x0 + 1}, ys[4] = {y0, y0, y0 + 1, y0 + 1};
  const double ws[4] = {(1 - ay) * (1 - ax), (1 - ay) * ax, ay * (1 - ax), ay * ax};
  for (int k = 0; k < 4; ++k) {
    // Clamped at the map's edge, as a texture sampler with clamp-to-edge.
    s.texel[k] = std::clamp(ys[k], 0, H - 1) * W + std::clamp(xs[k], 0, W - 1);
    s.weight[k] = ws[k];
  }
  return s;
}

Eigen::VectorXd sample_map(const TriMesh& mesh, const std::vector<float>& map, int H, int W) {
  if (!mesh.has_halfedge_texcoords2D()) throw std::invalid_argument("tensorize: the mesh has no UVs");
  if (map.size() != size_t(H) * size_t(W)) throw std::invalid_argument("tensorize: map size does not match");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(Eigen::Index(mesh.n_vertices()));
  Eigen::VectorXi count = Eigen::VectorXi::Zero(Eigen::Index(mesh.n_vertices()));
  for (auto f : mesh.faces())
    for (auto h : mesh.fh_range(f)) {
      auto tc = mesh.texcoord2D(h);
      const BilinearStencil st = bilinear_stencil(tc[0], tc[1], H, W);
      double v = 0;
      for (int k = 0; k < 4; ++k) v += st.weight[k] * double(map[size_t(st.texel[k])]);
      const int vi = mesh.to_vertex_handle(h).idx();
      sum[vi] += v, count[vi] += 1;
    }
  for (Eigen::Index i = 0; i < sum.size(); ++i)
    if (count[i]) sum[i] /= count[i];
  return sum;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> sampling_operator(const TriMesh& mesh, int H, int W) {
  if (!mesh.has_halfedge_texcoords2D()) throw std::invalid_argument("tensorize: the mesh has no UVs");
  std::vector<int> corners(mesh.n_vertices(), 0);
  for (auto f : mesh.faces())
    for (auto h : mesh.fh_range(f)) ++corners[size_t(mesh.to_vertex_handle(h).idx())];
  std::vector<Eigen::Triplet<double>> a;
  for (auto f : mesh.faces())
    for (auto h : mesh.fh_range(f)) {
      const auto tc = mesh.texcoord2D(h);
      const int v = mesh.to_vertex_handle(h).idx();
      const BilinearStencil st = bilinear_stencil(tc[0], tc[1], H, W);
      for (int k = 0; k < 4; ++k)
        if (st.weight[k] != 0) a.emplace_back(v, st.texel[k], st.weight[k] / corners[size_t(v)]);
    }
  Eigen::SparseMatrix<double, Eigen::RowMajor> S(Eigen::Index(mesh.n_vertices()), Eigen::Index(H) * W);
  S.setFromTriplets(a.begin(), a.end());  // duplicates (clamped stencils, seams) add up
  return S;
}

}  // namespace furrow
