#include "nodes/stages/render/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/vertex_normals.h"

namespace furrow {

Camera frame_mesh(const TriMesh& mesh, const Eigen::Vector3d& view, double fov_degrees, double margin, double aspect,
                  const Eigen::Matrix3d& facing) {
  Camera cam;
  cam.fov_degrees = fov_degrees;
  const Eigen::Vector3d back = facing * view.normalized();
  cam.up = facing * (std::abs(view.normalized().y()) > 0.99 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(0, 1, 0));
  // The image plane's axes, as render_mesh builds them.
  const Eigen::Vector3d right = (-back).cross(cam.up).normalized(), up = right.cross(-back);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;  // extent along right, up, back
  for (auto v : mesh.vertices()) {
    const auto p = mesh.point(v);
    const Eigen::Vector3d q(p[0], p[1], p[2]), e(q.dot(right), q.dot(up), q.dot(back));
    lo = lo.cwiseMin(e), hi = hi.cwiseMax(e);
  }
  if (mesh.n_vertices() == 0) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  cam.target = mid.x() * right + mid.y() * up + mid.z() * back;
  // Half the visible height that holds the mesh's extent across the view.
  const double half_height = std::max({half.y(), half.x() / std::max(aspect, 1e-9), 1e-9}) * margin;
  cam.ortho_height = 2 * half_height;
  const double half_angle = (fov_degrees > 0 ? fov_degrees : 20) * M_PI / 360.0;
  // Distance to the nearest face of the box (the front of the face fills
  // the frame there); the box's depth puts its centre that much further.
  cam.eye = cam.target + back * (half_height / std::tan(half_angle) + half.z());
  return cam;
}

Eigen::Vector3d map_color(double t, ColorMap map) {
  t = std::clamp(t, 0.0, 1.0);
  if (map == ColorMap::Diverging) {  // blue - white - red
    const Eigen::Vector3d blue(0.23, 0.30, 0.75), white(0.96, 0.96, 0.96), red(0.71, 0.02, 0.15);
    return t < 0.5 ? Eigen::Vector3d(blue + (white - blue) * (t / 0.5)) : Eigen::Vector3d(white + (red - white) * ((t - 0.5) / 0.5));
  }
  // A perceptually ordered dark-blue → green → yellow ramp (viridis-like).
  static const Eigen::Vector3d stops[5] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55},
                                           {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  const double s = t * 4;
  const int i = std::min(3, int(s));
  return stops[i] + (stops[i + 1] - stops[i]) * (s - i);
}

namespace {

// Bilinear sample of a bump map at (u, v), clamped at its edges.
double sample_bump(const BumpMap& b, double u, double v) {
  const double fx = u * b.width - 0.5, fy = (1 - v) * b.height - 0.5;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const double ax = fx - x0, ay = fy - y0;
  auto at = [&](int y, int x) {
    y = std::clamp(y, 0, b.height - 1), x = std::clamp(x, 0, b.width - 1);
    return double(b.values[size_t(y) * size_t(b.width) + size_t(x)]);
  };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x0 + 1)) + ay * ((1 - ax) * at(y0 + 1, x0) + ax * at(y0 + 1, x0 + 1));
}

// The surface gradient of a UV function on a triangle is d_u·g_u + d_v·g_v,
// with (g_u, g_v) the dual basis of the tangents (∂P/∂u, ∂P/∂v).
struct TriangleDualBasis {
  Eigen::Vector3d g_u = Eigen::Vector3d::Zero(), g_v = Eigen::Vector3d::Zero();
};
TriangleDualBasis dual_basis(const Eigen::Vector3d p[3], const Eigen::Vector2d t[3]) {
  const Eigen::Vector3d e1 = p[1] - p[0], e2 = p[2] - p[0];
  const Eigen::Vector2d d1 = t[1] - t[0], d2 = t[2] - t[0];
  const double det = d1.x() * d2.y() - d2.x() * d1.y();
  TriangleDualBasis b;
  if (std::abs(det) < 1e-14) return b;  // degenerate in UV: no bump there
  const Eigen::Vector3d tu = (e1 * d2.y() - e2 * d1.y()) / det, tv = (e2 * d1.x() - e1 * d2.x()) / det;
  Eigen::Matrix2d g;
  g << tu.dot(tu), tu.dot(tv), tv.dot(tu), tv.dot(tv);
  if (std::abs(g.determinant()) < 1e-24) return b;
  const Eigen::Matrix2d gi = g.inverse();
  b.g_u = gi(0, 0) * tu + gi(0, 1) * tv;
  b.g_v = gi(1, 0) * tu + gi(1, 1) * tv;
  return b;
}

// Brightness of a unit camera-space normal (z toward the viewer) and the
// specular highlight, per material.
struct Shade {
  double diffuse, specular;
};
Shade shade(const Eigen::Vector3d& n, const RenderOptions& o) {
  if (o.material == Material::Clay) {
    static const Eigen::Vector3d key = Eigen::Vector3d(-0.45, 0.65, 0.62).normalized();
    static const Eigen::Vector3d fill = Eigen::Vector3d(0.7, -0.1, 0.7).normalized();
    static const Eigen::Vector3d half_key = (key + Eigen::Vector3d(0, 0, 1)).normalized();
    const double d = 0.12 + 0.78 * std::max(0.0, n.dot(key)) + 0.22 * std::max(0.0, n.dot(fill));
    return {d, 0.06 * std::pow(std::max(0.0, n.dot(half_key)), 24)};
  }
  const Eigen::Vector3d L = o.light_direction.normalized();
  const Eigen::Vector3d half_vec = (L + Eigen::Vector3d(0, 0, 1)).normalized();
  return {0.18 + 0.82 * std::max(0.0, n.dot(L)), o.specular * std::pow(std::max(0.0, n.dot(half_vec)), 40)};
}

void check_render_inputs(const TriMesh& mesh, const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.supersample < 1) throw std::invalid_argument("render: bad image size");
  if (o.scalar && size_t(o.scalar->size()) != mesh.n_vertices())
    throw std::invalid_argument("render: the scalar has " + std::to_string(o.scalar->size()) + " values for " +
                                std::to_string(mesh.n_vertices()) + " vertices");
  if (o.vertex_rgb && size_t(o.vertex_rgb->rows()) != mesh.n_vertices())
    throw std::invalid_argument("render: " + std::to_string(o.vertex_rgb->rows()) + " vertex colours for " +
                                std::to_string(mesh.n_vertices()) + " vertices");
  if (o.bump) {
    if (!mesh.has_halfedge_texcoords2D()) throw std::invalid_argument("render: a bump map needs the mesh's UVs; the mesh has none");
    if (!o.bump->values || o.bump->height < 2 || o.bump->width < 2) throw std::invalid_argument("render: the bump map is empty");
  }
}

// The vertices in the camera's frame (z toward the viewer), on the W × H
// screen (x, y in pixels, z the depth), and their normals in camera space.
struct ProjectedVertices {
  std::vector<Eigen::Vector3d> camera, screen, normal;
  bool ortho = false;
};
ProjectedVertices project_vertices(const TriMesh& mesh, const Camera& cam, int W, int H) {
  const Eigen::Vector3d fwd = (cam.target - cam.eye).normalized();
  const Eigen::Vector3d right = fwd.cross(cam.up).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  ProjectedVertices pv;
  pv.ortho = cam.fov_degrees <= 0;
  const double focal = pv.ortho ? H / cam.ortho_height : 0.5 * H / std::tan(cam.fov_degrees * M_PI / 360.0);
  // Vertex normals from the positions (area weighted), so a mesh whose
  // stored normals are stale still shades correctly.
  const Eigen::MatrixX3d vertex_normal = vertex_normals(triangles_of(mesh), positions_of(mesh));
  const size_t nv = mesh.n_vertices();
  pv.camera.resize(nv), pv.screen.resize(nv), pv.normal.resize(nv);
  for (auto v : mesh.vertices()) {
    const size_t i = size_t(v.idx());
    const auto p = mesh.point(v);
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - cam.eye;
    pv.camera[i] = Eigen::Vector3d(d.dot(right), d.dot(up), -d.dot(fwd));  // z < 0 in front
    const double depth = -pv.camera[i].z();
    const double s = pv.ortho ? focal : focal / std::max(depth, 1e-9);
    pv.screen[i] = Eigen::Vector3d(0.5 * W + s * pv.camera[i].x(), 0.5 * H - s * pv.camera[i].y(), depth);
    const Eigen::Vector3d n = vertex_normal.row(v.idx()).transpose();
    pv.normal[i] = Eigen::Vector3d(n.dot(right), n.dot(up), -n.dot(fwd));
  }
  return pv;
}

// Each vertex's colour under the colour map, or as given (empty with neither).
std::vector<Eigen::Vector3d> vertex_colors(const RenderOptions& o, size_t nv) {
  std::vector<Eigen::Vector3d> colors;
  if (!o.scalar && o.vertex_rgb) {
    for (size_t i = 0; i < nv; ++i) colors.push_back(o.vertex_rgb->row(Eigen::Index(i)).transpose().cwiseMax(0).cwiseMin(1));
    return colors;
  }
  if (!o.scalar) return colors;
  double lo = o.scalar_min.value_or(0), hi = o.scalar_max.value_or(0);
  if (!o.scalar_min || !o.scalar_max) {
    const double mn = o.scalar->minCoeff(), mx = o.scalar->maxCoeff();
    if (o.color_map == ColorMap::Diverging) {
      const double m = std::max({std::abs(mn), std::abs(mx), 1e-300});
      lo = o.scalar_min.value_or(-m), hi = o.scalar_max.value_or(m);
    } else {
      lo = o.scalar_min.value_or(mn), hi = o.scalar_max.value_or(mx);
    }
  }
  const double span = hi > lo ? hi - lo : 1;
  colors.resize(nv);
  for (size_t i = 0; i < nv; ++i) colors[i] = map_color(((*o.scalar)[Eigen::Index(i)] - lo) / span, o.color_map);
  return colors;
}

// One triangle of the mesh, as the rasterizer needs it.
struct ScreenTriangle {
  int id[3];
  Eigen::Vector2d uv[3];     // with a bump map
  TriangleDualBasis basis;   // with a bump map
};

// The colour of a pixel of `t` at barycentric weights w (perspective-corrected).
Eigen::Vector3d pixel_color(const ScreenTriangle& t, const double w[3], const ProjectedVertices& pv,
                            const std::vector<Eigen::Vector3d>& colors, const Eigen::Vector3d& base, const RenderOptions& o) {
  Eigen::Vector3d n = (w[0] * pv.normal[size_t(t.id[0])] + w[1] * pv.normal[size_t(t.id[1])] + w[2] * pv.normal[size_t(t.id[2])]).normalized();
  const bool back = n.z() < 0;
  if (o.bump) {
    // The displaced surface P + d·n has the normal n − ∇d (to first order).
    const Eigen::Vector2d uv = w[0] * t.uv[0] + w[1] * t.uv[1] + w[2] * t.uv[2];
    const double du = 1.0 / o.bump->width, dv = 1.0 / o.bump->height;
    const double gu = (sample_bump(*o.bump, uv.x() + du, uv.y()) - sample_bump(*o.bump, uv.x() - du, uv.y())) / (2 * du);
    const double gv = (sample_bump(*o.bump, uv.x(), uv.y() + dv) - sample_bump(*o.bump, uv.x(), uv.y() - dv)) / (2 * dv);
    n = (n - o.bump->scale * (gu * t.basis.g_u + gv * t.basis.g_v)).normalized();
  }
  if (back) n = -n;  // two-sided lighting
  const Shade sh = shade(n, o);
  Eigen::Vector3d col;
  if (!colors.empty()) {
    const Eigen::Vector3d m = w[0] * colors[size_t(t.id[0])] + w[1] * colors[size_t(t.id[1])] + w[2] * colors[size_t(t.id[2])];
    col = m * (1 - o.shading_with_colors + o.shading_with_colors * sh.diffuse) + Eigen::Vector3d::Constant(sh.specular);
  } else {
    col = base * sh.diffuse + Eigen::Vector3d::Constant(sh.specular);
  }
  return col.cwiseMax(0).cwiseMin(1);
}

// Scan-converts one triangle into `img` against the depth buffer.
void rasterize(const ScreenTriangle& t, const ProjectedVertices& pv, const std::vector<Eigen::Vector3d>& colors,
               const Eigen::Vector3d& base, const RenderOptions& o, cv::Mat& img, std::vector<float>& zbuf) {
  const int W = img.cols, H = img.rows;
  const Eigen::Vector3d &a = pv.screen[size_t(t.id[0])], &b = pv.screen[size_t(t.id[1])], &c = pv.screen[size_t(t.id[2])];
  if (a.z() <= 0 || b.z() <= 0 || c.z() <= 0) return;  // behind the camera
  const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, int(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(W - 1, int(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, int(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(H - 1, int(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double w[3];
      w[0] = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
      w[1] = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
      w[2] = 1 - w[0] - w[1];
      if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
      if (!pv.ortho) {  // perspective-correct interpolation weights
        w[0] /= a.z(), w[1] /= b.z(), w[2] /= c.z();
        const double s = w[0] + w[1] + w[2];
        w[0] /= s, w[1] /= s, w[2] /= s;
      }
      const float depth = float(w[0] * a.z() + w[1] * b.z() + w[2] * c.z());
      float& zb = zbuf[size_t(y) * size_t(W) + size_t(x)];
      if (depth >= zb) continue;
      zb = depth;
      const Eigen::Vector3d col = pixel_color(t, w, pv, colors, base, o);
      img.at<cv::Vec3b>(y, x) =
          cv::Vec3b(uchar(std::lround(col.z() * 255)), uchar(std::lround(col.y() * 255)), uchar(std::lround(col.x() * 255)));
    }
}

}  // namespace

cv::Mat render_mesh(const TriMesh& mesh, const RenderOptions& o) {
  check_render_inputs(mesh, o);
  const Camera cam = o.camera ? *o.camera : frame_mesh(mesh);
  const int W = o.width * o.supersample, H = o.height * o.supersample;
  const ProjectedVertices pv = project_vertices(mesh, cam, W, H);
  const std::vector<Eigen::Vector3d> colors = vertex_colors(o, mesh.n_vertices());
  const Eigen::Vector3d base = o.material == Material::Clay ? Eigen::Vector3d(0.80, 0.80, 0.79) : o.base_color;

  cv::Mat img(H, W, CV_8UC3);
  img.setTo(cv::Scalar(o.background.z() * 255, o.background.y() * 255, o.background.x() * 255));
  std::vector<float> zbuf(size_t(W) * size_t(H), std::numeric_limits<float>::infinity());
  for (auto f : mesh.faces()) {
    ScreenTriangle t;
    int k = 0;
    for (auto h : mesh.fh_range(f)) {
      t.id[k] = mesh.to_vertex_handle(h).idx();
      if (o.bump) t.uv[k] = Eigen::Vector2d(mesh.texcoord2D(h)[0], mesh.texcoord2D(h)[1]);
      ++k;
    }
    if (o.bump) {
      const Eigen::Vector3d p[3] = {pv.camera[size_t(t.id[0])], pv.camera[size_t(t.id[1])], pv.camera[size_t(t.id[2])]};
      t.basis = dual_basis(p, t.uv);
    }
    rasterize(t, pv, colors, base, o, img, zbuf);
  }
  if (o.supersample == 1) return img;
  cv::Mat out;
  cv::resize(img, out, cv::Size(o.width, o.height), 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat hconcat_images(const std::vector<cv::Mat>& images, int gap) {
  if (images.empty()) return {};
  int h = 0, w = 0;
  for (auto& im : images) h = std::max(h, im.rows), w += im.cols + gap;
  cv::Mat out(h, w - gap, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (auto& im : images) {
    cv::Mat bgr = im;
    if (im.channels() == 1) cv::cvtColor(im, bgr, cv::COLOR_GRAY2BGR);
    bgr.copyTo(out(cv::Rect(x, 0, im.cols, im.rows)));
    x += im.cols + gap;
  }
  return out;
}

}  // namespace furrow
