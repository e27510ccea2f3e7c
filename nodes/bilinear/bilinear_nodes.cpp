// bilinear.build (bilinear.fit and bilinear.fit_identity: fit_nodes.cpp).
#include <fmt/format.h>

#include <random>

#include "graph/registry.h"
#include "graph/types/matrix.h"
#include "nodes/values/mesh.h"
#include "graph/types/metrics.h"
#include "nodes/bilinear/bilinear_value.h"
#include "nodes/bilinear/fit.h"
#include "nodes/capture/face_frame_value.h"
#include "nodes/face_model/face_model_value.h"

namespace furrow {

class BuildBilinearNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("bilinear.build", "2",
                    "Builds the bilinear face model (Eq. 1-3): the data tensor of the given subjects × (neutral + "
                    "each chosen expression at full weight), its N-mode SVD from the Gram matrices of the identity "
                    "and expression unfoldings, truncation and the reduced core. Reports the reconstruction error "
                    "on held-out random faces (new subjects, mixed expressions), fitted on all vertices.")
        .input("model", "face_model", "the face model the faces come from")
        .input("identities", "matrix", "training subjects, one row of identity weights each")
        .output("bilinear", "bilinear_model", "the bilinear model")
        .output("metrics", "metrics", "bilinear_rms (held-out faces, model units), bilinear_train_rms, energy kept")
        .param_strings("expressions", {}, "expressions in the tensor besides the neutral (empty: all)")
        .param_int("k_id", 50, "identity components kept", 1, 10000)
        .param_int("k_exp", 25, "expression components kept", 1, 10000)
        .param_int("held_out", 6, "random held-out faces for bilinear_rms", 0, 10000)
        .param_int("seed", 1, "seed of the held-out faces", 0, 1e15);
  }
  void compute(ComputeContext& ctx) const override {
    const FaceModel& fm = ctx.in<FaceModelValue>("model")->model;
    const Eigen::MatrixXd& ids = ctx.in<Matrix>("identities")->value;
    std::vector<int> exprs;
    FaceTensor t;
    t.expression_names.push_back("neutral");
    if (ctx.params().get_strings("expressions").empty()) {
      for (int e = 0; e < fm.n_expressions(); ++e) exprs.push_back(e);
    } else {
      for (auto& name : ctx.params().get_strings("expressions")) {
        const int e = fm.expression_index(name);
        if (e < 0) throw std::runtime_error(fmt::format("face model '{}' has no expression '{}'", fm.name, name));
        exprs.push_back(e);
      }
    }
    for (int e : exprs) t.expression_names.push_back(fm.expression_names[size_t(e)]);
    t.identities = int(ids.rows()), t.expressions = int(exprs.size()) + 1;
    t.faces.resize(Eigen::Index(3 * fm.n_vertices()), Eigen::Index(t.identities) * t.expressions);
    for (int i = 0; i < t.identities; ++i) {
      ctx.check_cancelled();
      ctx.progress().update(i, t.identities + 1, "building the data tensor");
      const Eigen::VectorXd w_id = ids.row(i).transpose();
      for (int j = 0; j < t.expressions; ++j) {
        Eigen::VectorXd w_exp = Eigen::VectorXd::Zero(fm.n_expressions());
        if (j > 0) w_exp[exprs[size_t(j - 1)]] = 1;
        t.faces.col(Eigen::Index(i) * t.expressions + j) = expression_face(fm, w_id, w_exp);
      }
    }
    ctx.progress().update(t.identities, t.identities + 1, "N-mode SVD");
    auto out = std::make_shared<BilinearModelValue>();
    out->model = build_bilinear_model(t, int(ctx.params().get_int("k_id")), int(ctx.params().get_int("k_exp")), 0);
    out->landmarks = fm.landmarks;
    out->units = fm.units;
    const BilinearModel& bm = out->model;

    auto metrics = std::make_shared<Metrics>();
    metrics->set("bilinear_k_id", bm.k_id());
    metrics->set("bilinear_k_exp", bm.k_exp());
    metrics->set("bilinear_id_energy_kept", bm.id_energy.head(bm.k_id()).sum() / std::max(1e-300, bm.id_energy.sum()));
    metrics->set("bilinear_exp_energy_kept", bm.exp_energy.head(bm.k_exp()).sum() / std::max(1e-300, bm.exp_energy.sum()));
    double train = 0;
    for (int i = 0; i < t.identities; ++i)
      for (int j = 0; j < t.expressions; ++j) {
        const Eigen::VectorXd v = bm.evaluate(bm.u_id.row(i).transpose(), bm.u_exp.row(j).transpose());
        const double r = rms_distance(v, t.faces.col(Eigen::Index(i) * t.expressions + j));
        train += r * r;
      }
    metrics->set("bilinear_train_rms", std::sqrt(train / (double(t.identities) * t.expressions)));
    // Held-out faces: new subjects with one or two expressions mixed.
    const int held = int(ctx.params().get_int("held_out"));
    if (held > 0) {
      std::mt19937_64 rng(uint64_t(ctx.params().get_int("seed")));
      std::normal_distribution<double> normal(0, fm.identity_sigma);
      std::uniform_real_distribution<double> uni(0, 1);
      double sum = 0;
      FitOptions fo;
      fo.rigid = false;
      for (int h = 0; h < held; ++h) {
        Eigen::VectorXd w_id(fm.n_identity_modes()), w_exp = Eigen::VectorXd::Zero(fm.n_expressions());
        for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = normal(rng);
        for (int a = 0; a < 2 && !exprs.empty(); ++a) w_exp[exprs[size_t(uni(rng) * double(exprs.size())) % exprs.size()]] = 0.3 + 0.7 * uni(rng);
        const Eigen::VectorXd face = expression_face(fm, w_id, w_exp);
        const FitResult fr = fit_bilinear(bm, face, fo);
        sum += fr.marker_rms * fr.marker_rms;
      }
      metrics->set("bilinear_rms", std::sqrt(sum / held));
    }
    ctx.log().info(out->summary());
    ctx.out("bilinear", std::move(out));
    ctx.out("metrics", std::move(metrics));
  }
};
FURROW_NODE(BuildBilinearNode);


}  // namespace furrow
