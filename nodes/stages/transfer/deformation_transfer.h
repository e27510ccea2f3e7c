#pragma once
// Deformation transfer (Sumner & Popović 2004; the paper's Eq. 11 and 14
// reuse it): the target's triangles take on given affine transforms as
// closely as a connected mesh allows. Each triangle gets Sumner's fourth
// vertex off its plane, so a transform's normal part counts too; the
// unknowns are the target's vertices plus one fourth vertex per triangle,
// and x, y, z decouple into three solves with one matrix.
//
// The matrix depends only on the target's rest mesh and which vertices are
// pinned (they remove the translation null space), so it is factorized once
// and every expression or frame is a new right-hand side:
//
//   DeformationTransfer dt(F, target_rest, {anchor});
//   auto Q = deformation_gradients(F_src, source_rest, source_posed);
//   Eigen::MatrixX3d posed = dt.solve(Q, pinned_positions, correspondence);
//
// Plain Eigen in and out; no engine dependency.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <vector>

namespace furrow {

// One affine transform (its linear part) per triangle.
using TriangleTransforms = std::vector<Eigen::Matrix3d>;

// Sumner's frame of a triangle: columns b − a, c − a and n / sqrt(|n|),
// n = (b − a) × (c − a): the off-plane column scales like an edge, so the
// frame transforms like the surface. Singular for a degenerate triangle.
Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Per triangle, Q = frame(deformed) · frame(rest)⁻¹: the linear part of the
// affine map taking the rest triangle onto the deformed one (and its normal
// onto the deformed normal). Throws std::invalid_argument for mismatched
// sizes, and DegenerateTriangle naming the first degenerate rest triangle
// unless `degenerate` is given: then such a triangle gets the identity and
// is counted there (for rest shapes made by projection, where a few
// triangles may collapse).
TriangleTransforms deformation_gradients(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                                         const Eigen::MatrixX3d& deformed, int* degenerate = nullptr);

// Eq. 15's temporal term: argmin Σ‖M_s − M_t‖² + λ·Σ‖M_prev − M_t‖² over
// the unknown M_t is Sumner's problem with each target replaced by
// (M_s + λ·M_prev) / (1 + λ) (the objective is (1 + λ)‖M_t − that‖² plus a
// constant, the same factor on every triangle), so the same factorization
// solves it. `previous` empty (the first frame): `source` unchanged.
TriangleTransforms temporally_blended(const TriangleTransforms& source, const TriangleTransforms& previous, double lambda);

// Raised for a degenerate triangle; `triangle` is its row in F.
struct DegenerateTriangle : std::invalid_argument {
  DegenerateTriangle(int triangle, const std::string& what) : std::invalid_argument(what), triangle(triangle) {}
  int triangle;
};

// The linear map from a mesh's unknowns (its vertices, then one fourth
// vertex per triangle, one coordinate at a time) to its triangles'
// transforms relative to `rest`: row 3j + c gives column c of triangle j's
// transform, for the coordinate the unknowns hold. 3F × (V + F). Throws as
// deformation_gradients() does for a degenerate rest triangle.
Eigen::SparseMatrix<double> transform_operator(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest);

class DeformationTransfer {
 public:
  // Factorizes for the target mesh (F, rest). `pinned`: vertices whose
  // positions each solve gives (empty: the first vertex of every connected
  // piece, as each piece has a translation of its own to fix: a scan with a
  // separate eyeball or a stray vertex made the system singular).
  // `weights`: per triangle, how much its mismatch counts (empty: 1 each;
  // Sumner's many-to-many correspondence weighs a triangle by the number of
  // pairs it is in). Throws DegenerateTriangle, or std::invalid_argument for
  // an index out of range or a weight that is not positive.
  DeformationTransfer(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, std::vector<int> pinned = {},
                      const Eigen::VectorXd& weights = {});
  ~DeformationTransfer();
  DeformationTransfer(DeformationTransfer&&) noexcept;
  DeformationTransfer& operator=(DeformationTransfer&&) noexcept;

  // Positions of the target's vertices whose triangle j best takes on
  // transforms[correspondence[j]] (correspondence empty: transforms[j], one
  // to one), with the pinned vertices at `pinned_positions` (one row each, in
  // the order given to the constructor). Least squares over all triangles'
  // Frobenius mismatch, as Sumner's. Throws std::invalid_argument for sizes
  // or correspondence entries out of range.
  Eigen::MatrixX3d solve(const TriangleTransforms& transforms, const Eigen::MatrixX3d& pinned_positions,
                         const std::vector<int>& correspondence = {}) const;

  int vertices() const;
  int triangles() const;
  const std::vector<int>& pinned() const;
  // Factorizations done in this process so far (every constructor does
  // one): how tests and benchmarks check that frames share one.
  static long factorizations();

 private:
  static std::atomic<long>& factorization_count();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
