#pragma once
// A sparse symmetric positive-definite solver for systems whose pattern stays
// fixed while the values change (the stiffness steps of a registration, the
// closest-point weights of Sumner's correspondence): the fill-reducing
// ordering and symbolic analysis are done once, each factorize() is numeric
// only. Backed by CHOLMOD's supernodal Cholesky, which factors the dense
// blocks these meshes produce (4 × 4 per vertex in NICP) with BLAS; Eigen's
// simplicial LDLᵀ is kept selectable for comparison (make bench).
//
//   SparseCholesky chol;                 // supernodal
//   chol.factorize(N);                   // analyses N's pattern the first time
//   Eigen::MatrixXd x = chol.solve(b);   // N x = b, any number of columns
//
// CHOLMOD's headers stay in the .cpp. Plain Eigen in and out.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>

namespace furrow {

class SparseCholesky {
 public:
  enum class Method { supernodal, simplicial };
  explicit SparseCholesky(Method method = Method::supernodal);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  // Numeric factorization of `a` (symmetric; only its lower triangle is
  // read). The first call analyses the pattern; later calls reuse that
  // analysis, so they must pass the same pattern (explicit zeros count as
  // entries; a call with another size or entry count is analysed afresh).
  // Throws std::runtime_error when `a` is not positive definite.
  void factorize(const Eigen::SparseMatrix<double>& a);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  Method method() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
