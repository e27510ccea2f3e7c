#include "nodes/stages/face_model/procedural_head.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/geometry/boundary_loops.h"

namespace furrow {

namespace {

// The longest boundary loop (the rim; eyes and mouth are shorter), in the
// direction of its boundary halfedges.
std::vector<TriMesh::VertexHandle> outer_rim(const TriMesh& m) {
  std::vector<TriMesh::VertexHandle> best;
  for (auto& loop : boundary_loops(m))
    if (loop.size() > best.size()) best = std::move(loop);
  return best;
}

Eigen::Vector3d slerp(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t) {
  const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  if (angle < 1e-9) return a;
  // Nearly antipodal directions have no well-defined arc: bend through the top.
  if (angle > M_PI - 1e-3) {
    Eigen::Vector3d up = Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY().dot(a) * a;
    if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(a) * a;
    up.normalize();
    return t < 0.5 ? slerp(a, up, 2 * t) : slerp(up, b, 2 * t - 1);
  }
  return (std::sin((1 - t) * angle) * a + std::sin(t * angle) * b) / std::sin(angle);
}

}  // namespace

TriMesh close_into_head(const TriMesh& face, int rings) {
  if (rings < 1) throw std::invalid_argument("close_into_head: rings must be at least 1");
  const std::vector<TriMesh::VertexHandle> rim = outer_rim(face);
  if (rim.size() < 3) throw std::invalid_argument("close_into_head: the mesh has no boundary to close");
  // The skull: an ellipsoid a little wider than the rim, its dome rising
  // above the hairline (the face ends there, the cranium does not), centred
  // behind the face; so the sides and the back swell out from the rim as a
  // head's do, rather than running straight back from it.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (auto v : rim) {
    const auto p = face.point(v);
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  }
  const double half_width = 0.5 * (hi[0] - lo[0]), half_height = 0.5 * (hi[1] - lo[1]);
  const Eigen::Vector3d radii(1.1 * half_width, 1.05 * half_height, 0.95 * half_height);
  const Eigen::Vector3d centre(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]) + 0.12 * half_height, hi[2] - 0.85 * radii[2]);
  const Eigen::Vector3d back(0, 0, -1);
  TriMesh head = face;
  std::vector<std::vector<TriMesh::VertexHandle>> ring{rim};
  for (int r = 1; r <= rings; ++r) {
    const double t = double(r) / double(rings + 1);
    std::vector<TriMesh::VertexHandle> next;
    for (auto v : rim) {
      const auto p = face.point(v);
      const Eigen::Vector3d d = (Eigen::Vector3d(p[0], p[1], p[2]) - centre).cwiseQuotient(radii).normalized();
      // The first third of the rings blends from the rim onto the skull, so
      // the rim's edge does not stand as a ridge.
      const double s = std::min(1.0, 3.0 * r / double(rings + 1)), blend = s * s * (3 - 2 * s);
      const Eigen::Vector3d q =
          (1 - blend) * Eigen::Vector3d(p[0], p[1], p[2]) + blend * (centre + radii.cwiseProduct(slerp(d, back, t)));
      next.push_back(head.add_vertex(TriMesh::Point(q[0], q[1], q[2])));
    }
    ring.push_back(std::move(next));
  }
  const Eigen::Vector3d pole = centre + radii.cwiseProduct(back);
  const auto pole_v = head.add_vertex(TriMesh::Point(pole[0], pole[1], pole[2]));
  // Each strip walks the rim's direction, as the rim's boundary halfedges
  // do: the new triangles take the face's winding.
  const size_t n = rim.size();
  for (size_t r = 0; r + 1 < ring.size(); ++r)
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (i + 1) % n;
      head.add_face(ring[r][i], ring[r][j], ring[r + 1][j]);
      head.add_face(ring[r][i], ring[r + 1][j], ring[r + 1][i]);
    }
  for (size_t i = 0; i < n; ++i) head.add_face(ring.back()[i], ring.back()[(i + 1) % n], pole_v);
  // The new skin has no place in the face's UV square: its corners get
  // (0, 0), never left uninitialized.
  if (head.has_halfedge_texcoords2D())
    for (auto f : head.faces())
      if (f.idx() >= int(face.n_faces()))
        for (auto h : head.fh_range(f)) head.set_texcoord2D(h, TriMesh::TexCoord2D(0, 0));
  return head;
}

}  // namespace furrow
