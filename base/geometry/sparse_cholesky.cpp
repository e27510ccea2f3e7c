// SparseCholesky: Eigen's CHOLMOD wrapper (supernodal LLᵀ) or its own
// SimplicialLDLT, with the analysis kept while the pattern is unchanged.
#include "base/geometry/sparse_cholesky.h"

#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <mutex>
#include <stdexcept>

namespace furrow {

namespace {

// CHOLMOD's supernodes go to BLAS, and OpenBLAS (Debian's) runs a thread
// pool as wide as the machine inside every caller; CHOLMOD itself opens
// OpenMP regions of a fixed 4 threads (compiled in). With Furrow's own
// parallelism (nodes and frames on oneTBB, 2 cores here) those threads only
// spin: on a 6k-vertex NICP 46% of the time went to sched_yield, and the
// registration took 5.0 s against 2.5 s with both tamed (Eigen's simplicial LDLᵀ: 4.9 s; at 30k vertices 12.5 s against 98 s). So: OpenBLAS at one
// thread for the process (its setting is process-wide; Furrow runs no BLAS
// that wants more), and OpenMP's dynamic adjustment on for the calling
// thread while it factorizes (regions then take only the cores that are
// free), restored after. Looked up at run time, so another BLAS or OpenMP
// runtime is left alone.
void single_threaded_blas() {
  static std::once_flag once;
  std::call_once(once, [] {
    using Setter = void (*)(int);
    if (const auto set = reinterpret_cast<Setter>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  });
}

class OpenMpDynamic {
 public:
  OpenMpDynamic()
      : get_(reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "omp_get_dynamic"))),
        set_(reinterpret_cast<Setter>(dlsym(RTLD_DEFAULT, "omp_set_dynamic"))) {
    if (get_ && set_) previous_ = get_(), set_(1);
  }
  ~OpenMpDynamic() {
    if (get_ && set_) set_(previous_);
  }
  OpenMpDynamic(const OpenMpDynamic&) = delete;
  OpenMpDynamic& operator=(const OpenMpDynamic&) = delete;

 private:
  using Getter = int (*)();
  using Setter = void (*)(int);
  Getter get_;
  Setter set_;
  int previous_ = 0;
};

}  // namespace

struct SparseCholesky::Impl {
  Method method;
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> supernodal;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> simplicial;
  Eigen::Index rows = -1, nonzeros = -1;
  bool factorized = false;
};

SparseCholesky::SparseCholesky(Method method) : impl_(std::make_unique<Impl>()) {
  impl_->method = method;
  // CHOLMOD prints nothing of its own; failures come back through info().
  impl_->supernodal.cholmod().print = 0;
}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

SparseCholesky::Method SparseCholesky::method() const { return impl_->method; }

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& a) {
  Impl& m = *impl_;
  const bool same_pattern = a.rows() == m.rows && a.nonZeros() == m.nonzeros;
  Eigen::ComputationInfo info;
  if (m.method == Method::supernodal) {
    single_threaded_blas();
    const OpenMpDynamic dynamic;
    if (!same_pattern) m.supernodal.analyzePattern(a);
    m.supernodal.factorize(a);
    info = m.supernodal.info();
  } else {
    if (!same_pattern) m.simplicial.analyzePattern(a);
    m.simplicial.factorize(a);
    info = m.simplicial.info();
  }
  m.rows = a.rows(), m.nonzeros = a.nonZeros();
  m.factorized = info == Eigen::Success;
  if (!m.factorized) throw std::runtime_error("sparse Cholesky: the matrix is not positive definite");
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& b) const {
  const Impl& m = *impl_;
  if (!m.factorized) throw std::logic_error("sparse Cholesky: solve() before a successful factorize()");
  if (b.rows() != m.rows) throw std::invalid_argument("sparse Cholesky: the right-hand side has the wrong number of rows");
  if (m.method == Method::supernodal) return m.supernodal.solve(b);
  return m.simplicial.solve(b);
}

}  // namespace furrow
