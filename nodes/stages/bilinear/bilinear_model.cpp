#include "nodes/stages/bilinear/bilinear_model.h"

#include <stdexcept>

#include "base/geometry/mesh_arrays.h"

namespace furrow {
namespace {

// Eigenvectors of a symmetric Gram matrix, largest eigenvalue first, with a
// deterministic sign (largest-magnitude entry positive).
void sorted_eigen(const Eigen::MatrixXd& gram, Eigen::MatrixXd& vectors, Eigen::VectorXd& values) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
  if (es.info() != Eigen::Success) throw std::runtime_error("bilinear model: eigen-decomposition failed");
  const Eigen::Index n = gram.rows();
  vectors.resize(n, n), values.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    values[k] = std::max(0.0, es.eigenvalues()[n - 1 - k]);
    Eigen::VectorXd v = es.eigenvectors().col(n - 1 - k);
    Eigen::Index imax;
    v.cwiseAbs().maxCoeff(&imax);
    if (v[imax] < 0) v = -v;
    vectors.col(k) = v;
  }
}

}  // namespace

BilinearModel build_bilinear_model(const FaceTensor& t, int k_id, int k_exp, int neutral_expression) {
  const int I = t.identities, E = t.expressions;
  if (I < 1 || E < 1 || t.faces.cols() != Eigen::Index(I) * E || t.faces.rows() % 3 != 0)
    throw std::invalid_argument("bilinear model: the face tensor's shape does not match its identity/expression counts");
  if (neutral_expression < 0 || neutral_expression >= E) throw std::invalid_argument("bilinear model: bad neutral expression");
  const Eigen::Index rows = t.faces.rows();
  // Gram matrices of the mode-2 and mode-3 unfoldings.
  Eigen::MatrixXd g_id = Eigen::MatrixXd::Zero(I, I), g_exp = Eigen::MatrixXd::Zero(E, E);
  for (int j = 0; j < E; ++j) {
    Eigen::MatrixXd block(rows, I);  // all identities with expression j
    for (int i = 0; i < I; ++i) block.col(i) = t.faces.col(Eigen::Index(i) * E + j);
    g_id.noalias() += block.transpose() * block;
  }
  for (int i = 0; i < I; ++i) {
    const auto block = t.faces.middleCols(Eigen::Index(i) * E, E);  // identity i, all expressions
    g_exp.noalias() += block.transpose() * block;
  }
  BilinearModel m;
  m.vertices = int(rows / 3);
  m.expression_names = t.expression_names;
  m.neutral_expression = neutral_expression;
  Eigen::MatrixXd vid, vexp;
  sorted_eigen(g_id, vid, m.id_energy);
  sorted_eigen(g_exp, vexp, m.exp_energy);
  const int kid = std::clamp(k_id, 1, I), kexp = std::clamp(k_exp, 1, E);
  m.u_id = vid.leftCols(kid), m.u_exp = vexp.leftCols(kexp);
  // Core: C_r[:, a, b] = Σ_ij T[:, i, j] U_id[i, a] U_exp[j, b].
  m.core = Eigen::MatrixXd::Zero(rows, Eigen::Index(kid) * kexp);
  for (int j = 0; j < E; ++j) {
    Eigen::MatrixXd block(rows, I);
    for (int i = 0; i < I; ++i) block.col(i) = t.faces.col(Eigen::Index(i) * E + j);
    const Eigen::MatrixXd a = block * m.u_id;  // rows × kid
    for (int ai = 0; ai < kid; ++ai)
      for (int b = 0; b < kexp; ++b) m.core.col(Eigen::Index(ai) * kexp + b) += m.u_exp(j, b) * a.col(ai);
  }
  return m;
}

Eigen::MatrixXd BilinearModel::with_expression(const Eigen::VectorXd& w_exp) const {
  if (w_exp.size() != k_exp()) throw std::invalid_argument("bilinear model: expression vector has the wrong length");
  Eigen::MatrixXd out(core.rows(), k_id());
  for (int a = 0; a < k_id(); ++a) out.col(a) = core.middleCols(Eigen::Index(a) * k_exp(), k_exp()) * w_exp;
  return out;
}

Eigen::MatrixXd BilinearModel::with_identity(const Eigen::VectorXd& w_id) const {
  if (w_id.size() != k_id()) throw std::invalid_argument("bilinear model: identity vector has the wrong length");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(core.rows(), k_exp());
  for (int a = 0; a < k_id(); ++a) out += w_id[a] * core.middleCols(Eigen::Index(a) * k_exp(), k_exp());
  return out;
}

Eigen::VectorXd BilinearModel::evaluate(const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp) const {
  return with_expression(w_exp) * w_id;
}

Eigen::MatrixX3d BilinearModel::face(const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp) const {
  return rows_of(evaluate(w_id, w_exp));
}

}  // namespace furrow
