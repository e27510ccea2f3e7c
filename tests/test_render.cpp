// The renderer's bump mapping against geometry: a displacement map applied
// per pixel shades like the displaced surface itself.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "nodes/render/render.h"

using namespace furrow;

namespace {

// An n × n-vertex grid over [-1, 1]² in z = height(x, y), UVs (x + 1)/2, (y + 1)/2.
template <class Height>
TriMesh plane(int n, Height height) {
  TriMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      m.add_vertex(TriMesh::Point(x, y, height(x, y)));
    }
  m.request_halfedge_texcoords2D();
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      auto v = [&](int a, int b) { return TriMesh::VertexHandle(b * n + a); };
      for (auto f : {m.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1)), m.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1))})
        for (auto h : m.fh_range(f)) {
          const auto p = m.point(m.to_vertex_handle(h));
          m.set_texcoord2D(h, TriMesh::TexCoord2D((p[0] + 1) / 2, (p[1] + 1) / 2));
        }
    }
  return m;
}

// A map of height(x, y) over the plane's UVs, texel centres as the tensorization's.
template <class Height>
std::vector<float> height_map(int size, Height height) {
  std::vector<float> map(size_t(size) * size_t(size));
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c) {
      const double u = (c + 0.5) / size, v = 1 - (r + 0.5) / size;
      map[size_t(r) * size_t(size) + size_t(c)] = float(height(2 * u - 1, 2 * v - 1));
    }
  return map;
}

RenderOptions clay_front(int pixels) {
  RenderOptions o;
  o.width = o.height = pixels;
  o.material = Material::Clay;
  o.supersample = 1;
  Camera c;
  c.eye = {0, 0, 10}, c.fov_degrees = 0, c.ortho_height = 2.2;  // orthographic: pixels line up with both meshes
  o.camera = c;
  return o;
}

// Mean absolute grey difference over the central half of two renders.
double central_difference(const cv::Mat& a, const cv::Mat& b) {
  double sum = 0;
  int n = 0;
  for (int y = a.rows / 4; y < 3 * a.rows / 4; ++y)
    for (int x = a.cols / 4; x < 3 * a.cols / 4; ++x) {
      const cv::Vec3b p = a.at<cv::Vec3b>(y, x), q = b.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) sum += std::abs(int(p[k]) - int(q[k]));
      n += 3;
    }
  return sum / n;
}

// Standard deviation of the grey level along the image's central column.
double column_contrast(const cv::Mat& img) {
  double s = 0, s2 = 0;
  int n = 0;
  for (int y = img.rows / 4; y < 3 * img.rows / 4; ++y) {
    const double g = img.at<cv::Vec3b>(y, img.cols / 2)[1];
    s += g, s2 += g * g, ++n;
  }
  return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
}

}  // namespace

TEST(Render, ABumpMapShadesLikeTheDisplacedSurface) {
  // Furrows of 0.25 wavelength across y, 0.01 deep: far finer than the
  // coarse mesh (8 × 8 vertices, 0.29 apart), resolved by the 256² map and
  // by the fine mesh that carries them as geometry.
  auto furrows = [](double, double y) { return 0.01 * std::cos(2 * M_PI * y / 0.25); };
  const TriMesh coarse = plane(8, [](double, double) { return 0.0; });
  const TriMesh displaced = plane(257, furrows);
  const std::vector<float> map = height_map(256, furrows);
  RenderOptions bumped = clay_front(200);
  bumped.bump = BumpMap{map.data(), 256, 256, 1.0};
  const cv::Mat with_map = render_mesh(coarse, bumped), geometry = render_mesh(displaced, clay_front(200));
  const cv::Mat plain = render_mesh(coarse, clay_front(200));
  // The furrows show: the central column varies as much as the geometry's...
  EXPECT_GT(column_contrast(geometry), 5.0);
  EXPECT_NEAR(column_contrast(with_map), column_contrast(geometry), 0.15 * column_contrast(geometry));
  EXPECT_LT(column_contrast(plain), 0.5);
  // ...and pixel by pixel the two pictures agree far better than either
  // agrees with the plain coarse mesh.
  EXPECT_LT(central_difference(with_map, geometry), 0.2 * central_difference(plain, geometry));
  // A negative scale turns furrows into ridges: light and dark trade places.
  bumped.bump->scale = -1;
  EXPECT_GT(central_difference(render_mesh(coarse, bumped), geometry), central_difference(plain, geometry));
}

TEST(Render, ABumpMapNeedsUvsAndValues) {
  TriMesh no_uv;
  auto a = no_uv.add_vertex({0, 0, 0}), b = no_uv.add_vertex({1, 0, 0}), c = no_uv.add_vertex({0, 1, 0});
  no_uv.add_face(a, b, c);
  const std::vector<float> map(16, 0.f);
  RenderOptions o = clay_front(32);
  o.bump = BumpMap{map.data(), 4, 4, 1.0};
  EXPECT_THROW(render_mesh(no_uv, o), std::invalid_argument);
  o.bump = BumpMap{nullptr, 4, 4, 1.0};
  EXPECT_THROW(render_mesh(plane(3, [](double, double) { return 0.0; }), o), std::invalid_argument);
}
