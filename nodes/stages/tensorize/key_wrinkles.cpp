#include "nodes/stages/tensorize/key_wrinkles.h"

#include <stdexcept>

namespace furrow {

KeyWrinkles choose_key_wrinkles(const Eigen::MatrixXd& D, int max_keys, double tolerance) {
  if (max_keys < 1) throw std::invalid_argument("choose_key_wrinkles: at least one key");
  if (D.cols() == 0) throw std::invalid_argument("choose_key_wrinkles: no frames");
  KeyWrinkles out;
  const double total = D.norm();
  Eigen::MatrixXd residual = D;
  Eigen::MatrixXd basis(D.rows(), 0);  // orthonormal span of the keys so far
  while (int(out.keys.size()) < std::min<int>(max_keys, int(D.cols()))) {
    Eigen::Index worst = 0;
    const double left = residual.colwise().norm().maxCoeff(&worst);
    if (total == 0 || left <= 1e-12 * total) break;
    if (!out.keys.empty() && residual.norm() <= tolerance * total) break;
    out.keys.push_back(int(worst));
    Eigen::VectorXd q = residual.col(worst) / left;
    q -= basis * (basis.transpose() * q);  // once more against rounding
    q.normalize();
    basis.conservativeResize(Eigen::NoChange, basis.cols() + 1);
    basis.col(basis.cols() - 1) = q;
    residual -= q * (q.transpose() * residual);
  }
  Eigen::MatrixXd K(D.rows(), Eigen::Index(out.keys.size()));
  for (size_t k = 0; k < out.keys.size(); ++k) K.col(Eigen::Index(k)) = D.col(out.keys[k]);
  out.weights = K.cols() ? Eigen::MatrixXd(K.colPivHouseholderQr().solve(D).transpose()) : Eigen::MatrixXd::Zero(D.cols(), 0);
  out.relative_rms = total > 0 ? (D - K * out.weights.transpose()).norm() / total : 0.0;
  return out;
}

}  // namespace furrow
