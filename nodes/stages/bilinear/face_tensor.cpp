#include "nodes/stages/bilinear/face_tensor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/bilinear/fit.h"

namespace furrow {

namespace {
// The model's expression index of each of the tensor's non-neutral expressions.
std::vector<int> expression_indices(const FaceModel& model, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& name : names) {
    const int e = model.expression_index(name);
    if (e < 0) throw std::invalid_argument(fmt::format("face model '{}' has no expression '{}'", model.name, name));
    out.push_back(e);
  }
  return out;
}
}  // namespace

FaceTensor face_tensor_of(const FaceModel& model, const Eigen::MatrixXd& identities, const std::vector<std::string>& expressions,
                          const std::function<void(int)>& on_identity) {
  std::vector<int> exprs;
  if (expressions.empty())
    for (int e = 0; e < model.n_expressions(); ++e) exprs.push_back(e);
  else
    exprs = expression_indices(model, expressions);
  FaceTensor t;
  t.expression_names.push_back("neutral");
  for (int e : exprs) t.expression_names.push_back(model.expression_names[size_t(e)]);
  t.identities = int(identities.rows()), t.expressions = int(exprs.size()) + 1;
  t.faces.resize(Eigen::Index(3 * model.n_vertices()), Eigen::Index(t.identities) * t.expressions);
  for (int i = 0; i < t.identities; ++i) {
    if (on_identity) on_identity(i);
    const Eigen::VectorXd w_id = identities.row(i).transpose();
    for (int j = 0; j < t.expressions; ++j) {
      Eigen::VectorXd w_exp = Eigen::VectorXd::Zero(model.n_expressions());
      if (j > 0) w_exp[exprs[size_t(j - 1)]] = 1;
      t.faces.col(Eigen::Index(i) * t.expressions + j) = stacked_of(expression_face(model, w_id, w_exp));
    }
  }
  return t;
}

BilinearQuality bilinear_quality(const BilinearModel& bm, const FaceTensor& t) {
  BilinearQuality q;
  q.k_id = bm.k_id(), q.k_exp = bm.k_exp();
  q.id_energy_kept = bm.id_energy.head(bm.k_id()).sum() / std::max(1e-300, bm.id_energy.sum());
  q.exp_energy_kept = bm.exp_energy.head(bm.k_exp()).sum() / std::max(1e-300, bm.exp_energy.sum());
  double sum = 0;
  for (int i = 0; i < t.identities; ++i)
    for (int j = 0; j < t.expressions; ++j) {
      const Eigen::VectorXd v = bm.evaluate(bm.u_id.row(i).transpose(), bm.u_exp.row(j).transpose());
      const double r = stacked_rms_distance(v, t.faces.col(Eigen::Index(i) * t.expressions + j));
      sum += r * r;
    }
  q.train_rms = std::sqrt(sum / (double(t.identities) * t.expressions));
  return q;
}

double held_out_fit_rms(const BilinearModel& bm, const FaceModel& model, const FaceTensor& t, int count, uint64_t seed) {
  const std::vector<int> exprs =
      expression_indices(model, std::vector<std::string>(t.expression_names.begin() + 1, t.expression_names.end()));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0, model.identity_sigma);
  std::uniform_real_distribution<double> uni(0, 1);
  FitOptions fo;
  fo.rigid = false;
  double sum = 0;
  for (int h = 0; h < count; ++h) {
    Eigen::VectorXd w_id(model.n_identity_modes()), w_exp = Eigen::VectorXd::Zero(model.n_expressions());
    for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = normal(rng);
    for (int a = 0; a < 2 && !exprs.empty(); ++a) w_exp[exprs[size_t(uni(rng) * double(exprs.size())) % exprs.size()]] = 0.3 + 0.7 * uni(rng);
    const FitResult fr = fit_bilinear(bm, expression_face(model, w_id, w_exp), fo);
    sum += fr.marker_rms * fr.marker_rms;
  }
  return count > 0 ? std::sqrt(sum / count) : 0.0;
}

}  // namespace furrow
