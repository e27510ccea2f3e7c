#pragma once
// A low-pass filter for a scalar field on a triangle mesh: s solves
// (M + ℓ²·L) s = M·d, with L the cotangent Laplacian and M the lumped
// (barycentric) vertex areas. A sinusoid of wavelength w on a flat patch
// keeps 1 / (1 + (2πℓ / w)²) of its amplitude, so with ℓ = 5 mm a 5 mm
// wrinkle keeps 2.5% and a 10 cm bulge 91%, whatever the mesh's density
// (the subdivided targets are dense only where they have wrinkles, which a
// graph Laplacian would smooth less). The matrix is symmetric positive
// definite and factorized once per mesh; each apply() is one solve.
//
//   SurfaceLowPass low(F, V, 0.5);               // ℓ in V's units
//   Eigen::VectorXd smooth = low.apply(d);        // one value per vertex
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <memory>

namespace furrow {

class SurfaceLowPass {
 public:
  // Throws std::invalid_argument for a length that is not positive or
  // faces that name a vertex V lacks. Vertices in no triangle keep their
  // values (their row is the identity).
  SurfaceLowPass(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, double length);
  ~SurfaceLowPass();
  SurfaceLowPass(SurfaceLowPass&&) noexcept;
  SurfaceLowPass& operator=(SurfaceLowPass&&) noexcept;

  // Throws std::invalid_argument when d has another size than V's rows.
  Eigen::VectorXd apply(const Eigen::VectorXd& d) const;
  double length() const;
  Eigen::Index size() const;  // the vertices it filters

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
