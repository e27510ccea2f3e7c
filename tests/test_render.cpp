// The renderer's bump mapping against geometry: a displacement map applied
// per pixel shades like the displaced surface itself.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "nodes/stages/render/caption.h"
#include "base/geometry/face_facing.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/render/picture_settings.h"
#include "nodes/stages/render/render.h"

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

// Per-vertex colours: a mesh coloured red on one half and blue on the other
// renders red and blue there (shaded, so compared by dominant channel), and
// a colour count that is not the vertex count is an error.
TEST(Render, VertexColoursShowWhereTheyAreGiven) {
  TriMesh m = plane(20, [](double, double) { return 0.0; });
  Eigen::MatrixX3d rgb(m.n_vertices(), 3);
  for (auto v : m.vertices()) rgb.row(v.idx()) = m.point(v)[0] < 0 ? Eigen::RowVector3d(1, 0, 0) : Eigen::RowVector3d(0, 0, 1);
  RenderOptions o;
  o.width = o.height = 64;
  o.vertex_rgb = &rgb;
  const cv::Mat img = render_mesh(m, o);
  int red_left = 0, blue_right = 0, painted = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
      ++painted;
      if (x < img.cols / 2 - 4 && p[2] > p[0] + 40) ++red_left;
      if (x > img.cols / 2 + 4 && p[0] > p[2] + 40) ++blue_right;
    }
  ASSERT_GT(painted, 500);
  EXPECT_GT(red_left + blue_right, painted * 3 / 4);
  Eigen::MatrixX3d few = rgb.topRows(3);
  o.vertex_rgb = &few;
  EXPECT_THROW(render_mesh(m, o), std::invalid_argument);
}

// Captions: placeholders filled with their formats, braces escaped, an
// unknown name or an unclosed brace an error; the strip is added below.
TEST(Render, CaptionsFillTheirValuesAndGoBelowThePicture) {
  const double score = 3.14159, age = 12;
  auto lookup = [&](const std::string& n) -> const double* { return n == "score" ? &score : n == "age" ? &age : nullptr; };
  EXPECT_EQ(fill_caption("score {score:.1f}, age {age:.0f} {{y}}", lookup), "score 3.1, age 12 {y}");
  EXPECT_EQ(fill_caption("plain", lookup), "plain");
  EXPECT_THROW(fill_caption("{missing}", lookup), std::invalid_argument);
  EXPECT_THROW(fill_caption("{score", lookup), std::invalid_argument);
  EXPECT_THROW(fill_caption("{score:.q}", lookup), std::invalid_argument);
  const cv::Mat img(40, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat out = add_caption(img, "one\ntwo");
  EXPECT_EQ(out.cols, img.cols);
  EXPECT_GT(out.rows, img.rows + 20);
  EXPECT_EQ(cv::countNonZero(out(cv::Rect(0, 0, 200, 40)).reshape(1)), 0);  // the picture itself untouched
  cv::Mat strip;
  cv::cvtColor(out(cv::Rect(0, 40, 200, out.rows - 40)), strip, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(strip < 128), 20);  // text drawn
  EXPECT_EQ(add_caption(img, "").rows, img.rows);
}

// A face written in another axis convention (z-up, looking along -y, as
// scans often are) is pictured as the same face written y-up: its facing
// (base/geometry/face_facing.h) is exactly the turn, and the renders agree pixel for
// pixel; a face tilted a little keeps the upright frame.
TEST(Render, AFaceWrittenZUpIsPicturedFromItsFront) {
  const FaceModel m = make_procedural_face({40});
  const Eigen::MatrixX3d V = positions_of(m.neutral);
  EXPECT_TRUE(face_facing(V, m.landmarks).isIdentity());
  Eigen::Matrix3d turn;  // (x, y, z) -> (x, -z, y): up to +z, front to -y
  turn << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::MatrixX3d turned = V * turn.transpose();
  const Eigen::Matrix3d facing = face_facing(turned, m.landmarks);
  EXPECT_TRUE(facing.isApprox(turn)) << facing;
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(face_facing(V * tilt.transpose(), m.landmarks).isIdentity());
  EXPECT_TRUE(face_facing(V, std::vector<int>(68, -1)).isIdentity()) << "no landmarks: as written";
  PictureSettings s;
  s.width = 200, s.height = 240;
  const TriMesh turned_mesh = mesh_with_positions(m.neutral, turned);
  const cv::Mat upright = render_mesh(m.neutral, picture_options(s, m.neutral));
  const cv::Mat as_turned = render_mesh(turned_mesh, picture_options(s, turned_mesh, facing));
  const cv::Mat from_z = render_mesh(turned_mesh, picture_options(s, turned_mesh));
  cv::Mat diff;
  cv::absdiff(upright, as_turned, diff);
  EXPECT_LT(cv::mean(diff)[0], 0.5) << "the turned face, seen from its front, is the upright one's picture";
  cv::absdiff(upright, from_z, diff);
  EXPECT_GT(cv::mean(diff)[0], 20) << "from +z it is another picture (the top of the head)";
}
