#include "nodes/stages/learning/principal_components.h"

#include "nodes/stages/learning/map_source.h"

#include <algorithm>
#include <stdexcept>

namespace furrow {

PrincipalComponents principal_components(const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>& rows,
                                         int count, int max_rows) {
  if (rows.rows() < 2) throw std::invalid_argument("principal components need at least 2 rows");
  const std::vector<size_t> picked = strided_indices(size_t(rows.rows()), size_t(std::max(1, max_rows)));
  const Eigen::Index n = Eigen::Index(picked.size());
  Eigen::MatrixXd x(n, rows.cols());
  for (Eigen::Index i = 0; i < n; ++i) x.row(i) = rows.row(Eigen::Index(picked[size_t(i)])).cast<double>();
  PrincipalComponents pc;
  const Eigen::VectorXd mean = x.colwise().mean().transpose();
  x.rowwise() -= mean.transpose();
  // The N × N Gram matrix's eigenvectors give the directions (X^T u / |X^T u|)
  // without forming the T × T covariance.
  const Eigen::MatrixXd gram = x * x.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  const double largest = std::max(eig.eigenvalues().maxCoeff(), 0.0);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = n - 1; j >= 0 && int(kept.size()) < count; --j)
    if (eig.eigenvalues()[j] > 1e-10 * largest && largest > 0) kept.push_back(j);
  pc.mean = mean.cast<float>();
  pc.directions.resize(rows.cols(), Eigen::Index(kept.size()));
  pc.sd.resize(Eigen::Index(kept.size()));
  for (size_t c = 0; c < kept.size(); ++c) {
    const double lambda = eig.eigenvalues()[kept[c]];
    Eigen::VectorXd d = x.transpose() * eig.eigenvectors().col(kept[c]);
    d /= d.norm();
    pc.directions.col(Eigen::Index(c)) = d.cast<float>();
    pc.sd[Eigen::Index(c)] = float(std::sqrt(lambda / double(std::max<Eigen::Index>(1, n - 1))));
  }
  return pc;
}

}  // namespace furrow
