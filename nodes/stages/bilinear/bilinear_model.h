#pragma once
// The bilinear face model of the paper (Eq. 1–3). The data tensor T holds
// faces as 3·V × identities × expressions; its N-mode SVD is computed from
// the eigen-decompositions of the small Gram matrices of the identity and
// expression unfoldings (I×I and E×E) instead of an SVD of a 3V×(I·E)
// matrix, the factors are truncated, and the reduced core
// C_r = T ×2 U_idᵀ ×3 U_expᵀ gives every face as V = C_r ×2 w_idᵀ ×3 w_expᵀ.
// Plain Eigen.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace furrow {

// Faces stacked as columns: column i·E + j is identity i with expression j.
struct FaceTensor {
  int identities = 0, expressions = 0;
  Eigen::MatrixXd faces;  // 3V × (I·E)
  std::vector<std::string> expression_names;
};

struct BilinearModel {
  int vertices = 0;
  Eigen::MatrixXd core;         // 3V × (K_id·K_exp); column a·K_exp + b
  Eigen::MatrixXd u_id, u_exp;  // I × K_id, E × K_exp (rows: training weights)
  Eigen::VectorXd id_energy, exp_energy;  // eigenvalues of the Gram matrices (all, descending)
  std::vector<std::string> expression_names;
  int neutral_expression = 0;   // row of u_exp that is the neutral face

  int k_id() const { return int(u_id.cols()); }
  int k_exp() const { return int(u_exp.cols()); }
  // V = C_r ×2 w_id ×3 w_exp as V × 3 positions, the layout every library
  // takes; evaluate gives the same face as the core's stacked column.
  Eigen::MatrixX3d face(const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp) const;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& w_id, const Eigen::VectorXd& w_exp) const;
  // C_r ×3 w_exp as a 3V × K_id matrix (linear in w_id), and C_r ×2 w_id
  // as a 3V × K_exp matrix (linear in w_exp).
  Eigen::MatrixXd with_expression(const Eigen::VectorXd& w_exp) const;
  Eigen::MatrixXd with_identity(const Eigen::VectorXd& w_id) const;
};

// Truncation to at most k_id / k_exp components (capped at the tensor's sizes).
BilinearModel build_bilinear_model(const FaceTensor& tensor, int k_id = 50, int k_exp = 25, int neutral_expression = 0);

}  // namespace furrow
