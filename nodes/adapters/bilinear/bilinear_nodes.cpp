// bilinear.build (bilinear.fit and bilinear.fit_identity: fit_nodes.cpp).
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/bilinear/face_tensor.h"
#include "nodes/values/bilinear_value.h"
#include "nodes/values/face_model_value.h"

namespace furrow {

namespace {

struct BuildBilinearOptions {
  std::vector<std::string> expressions = {};
  int64_t k_id = 50;
  int64_t k_exp = 25;
  int64_t held_out = 6;
  int64_t seed = 1;
};

const ParamBinding<BuildBilinearOptions>& build_bilinear_params() {
  static const auto b =
      ParamBinding<BuildBilinearOptions>()
          .add("expressions", &BuildBilinearOptions::expressions, "expressions in the tensor besides the neutral (empty: all)")
          .add("k_id", &BuildBilinearOptions::k_id, "identity components kept", 1, 10000)
          .add("k_exp", &BuildBilinearOptions::k_exp, "expression components kept", 1, 10000)
          .add("held_out", &BuildBilinearOptions::held_out, "random held-out faces for bilinear_rms", 0, 10000)
          .add("seed", &BuildBilinearOptions::seed, "seed of the held-out faces", 0, 1e15);
  return b;
}

}  // namespace

class BuildBilinearNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr In<Matrix> kIdentities{"identities"};
  static constexpr Out<BilinearModelValue> kBilinear{"bilinear"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return build_bilinear_params().declare(
        NodeSpec("bilinear.build", "2",
                 "Builds the bilinear face model (Eq. 1-3): the data tensor of the given subjects × (neutral + "
                 "each chosen expression at full weight), its N-mode SVD from the Gram matrices of the identity "
                 "and expression unfoldings, truncation and the reduced core. Reports the reconstruction error "
                 "on held-out random faces (new subjects, mixed expressions), fitted on all vertices.")
            .input(kModel, "the face model the faces come from")
            .input(kIdentities, "training subjects, one row of identity weights each")
            .output(kBilinear, "the bilinear model")
            .output(kMetrics, "bilinear_rms (held-out faces, model units), bilinear_train_rms, energy kept"));
  }
  void compute(ComputeContext& ctx) const override {
    const BuildBilinearOptions o = build_bilinear_params().read(ctx.params());
    const FaceModel& fm = ctx.in(kModel)->model;
    const Eigen::MatrixXd& ids = ctx.in(kIdentities)->value;
    const FaceTensor t = face_tensor_of(fm, ids, o.expressions, [&](int i) {
      ctx.check_cancelled();
      ctx.progress().update(i, ids.rows() + 1, "building the data tensor");
    });
    ctx.progress().update(double(ids.rows()), double(ids.rows()) + 1, "N-mode SVD");
    auto out = std::make_shared<BilinearModelValue>();
    out->model = build_bilinear_model(t, int(o.k_id), int(o.k_exp), 0);
    out->landmarks = fm.landmarks;
    out->units = fm.units;

    BilinearQuality q = bilinear_quality(out->model, t);
    if (const int held = int(o.held_out); held > 0) q.held_out_rms = held_out_fit_rms(out->model, fm, t, held, uint64_t(o.seed));
    auto metrics = std::make_shared<Metrics>();
    metrics->set("bilinear_k_id", q.k_id);
    metrics->set("bilinear_k_exp", q.k_exp);
    metrics->set("bilinear_id_energy_kept", q.id_energy_kept);
    metrics->set("bilinear_exp_energy_kept", q.exp_energy_kept);
    metrics->set("bilinear_train_rms", q.train_rms);
    if (q.held_out_rms) metrics->set("bilinear_rms", *q.held_out_rms);
    ctx.log().info(out->summary());
    ctx.out(kBilinear, std::move(out));
    ctx.out(kMetrics, std::move(metrics));
  }
};
FURROW_NODE(BuildBilinearNode);

}  // namespace furrow
