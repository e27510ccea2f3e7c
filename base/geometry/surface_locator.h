#pragma once
// Closest points on a triangle mesh: a k-d tree over the vertices gives
// candidates, their triangles give the point, as (triangle, barycentric
// coordinates) so the same surface point can be found on another shape of
// the same mesh (a target's expression, an animation frame). Plain Eigen +
// nanoflann.
#include <Eigen/Dense>
#include <memory>
#include <vector>

namespace furrow {

struct SurfacePoint {
  int triangle = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // weights of the triangle's corners
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      // the triangle's unit normal
  // The closest point lies on the mesh's border (a border edge or vertex):
  // the query is beyond the surface's edge, its match only the edge's
  // nearest point (or it sits exactly on the edge).
  bool beyond_border = false;
  bool found() const { return triangle >= 0; }
};

class SurfaceLocator {
 public:
  SurfaceLocator(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);
  ~SurfaceLocator();
  SurfacePoint closest(const Eigen::Vector3d& p) const;
  // The closest point among triangles whose unit normal n_t has
  // n_t · normal ≥ min_cos (Sumner's "closest valid point"); found() is
  // false when none of the nearby triangles qualifies.
  SurfacePoint closest_compatible(const Eigen::Vector3d& p, const Eigen::Vector3d& normal, double min_cos) const;
  // `s` (found on this mesh) is beyond the border or on a triangle with a
  // corner on it: the mesh's border band.
  bool touches_border(const SurfacePoint& s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The closest point on triangle (a, b, c) to p (Ericson's region test).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

// The surface point `s` (found on one shape of mesh F) on another shape of F.
Eigen::Vector3d point_on(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& shape, const SurfacePoint& s);

}  // namespace furrow
