// transfer.expression: the reference face takes on a target's expression
// (paper 6.1, Eq. 11, Fig. 5): the extended scheme or Sumner's original.
#include <fmt/format.h>

#include <cmath>

#include "graph/api/registry.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/face_model_value.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/adapters/shared/marker_params.h"
#include "nodes/adapters/shared/registration_metrics.h"
#include "nodes/stages/transfer/deformation_check.h"
#include "nodes/stages/transfer/expression_transfer.h"
#include "nodes/adapters/shared/plausibility_param.h"

namespace furrow {

namespace {

struct ExpressionTransferOptions {
  std::string scheme = "extended";
  std::vector<double> reference_markers;
  std::vector<double> target_markers;
};

const ParamBinding<ExpressionTransferOptions>& expression_transfer_params() {
  using O = ExpressionTransferOptions;
  static const auto b =
      ParamBinding<O>()
          .choice("scheme", &O::scheme, {"extended", "original", "nearest_centroid"},
                  "extended (Eq. 11) | original (Sumner & Popovic's correspondence) | nearest_centroid (baseline)")
          .add("reference_markers", &O::reference_markers, "reference vertex indices (empty: the reference model's landmarks)")
          .add("target_markers", &O::target_markers, "target vertex indices (empty: the target model's landmarks)");
  return b;
}

}  // namespace

class ExpressionTransferNode final : public Node {
  static constexpr In<Mesh> kReference{"reference"};
  static constexpr In<Mesh> kTargetNeutral{"target_neutral"};
  static constexpr In<Mesh> kTargetExpression{"target_expression"};
  static constexpr OptionalIn<FaceModelValue> kReferenceModel{"reference_model"};
  static constexpr OptionalIn<FaceModelValue> kTargetModel{"target_model"};
  static constexpr OptionalIn<Mesh> kTruth{"truth"};
  static constexpr OptionalIn<Mesh> kRegisteredNeutral{"registered_neutral"};
  static constexpr Out<Mesh> kExpression{"expression"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("transfer.expression", "4",
                    "Gives the reference neutral S_n the expression of a target of another topology (T_n -> T_e). "
                    "scheme extended (the paper's Eq. 11): S_n registered onto T_n (NICP: S~_n), carried onto T_e with "
                    "the target's own triangle motion (S~_e: the same points, so S~_n -> S~_e is the expression alone), "
                    "the per-triangle transforms between the two applied one to one to S_n's own triangles; scheme "
                    "original (Sumner & Popovic 2004): the T_n -> T_e transforms given to S_n's triangles through "
                    "Sumner's correspondence (T_n deformed onto S_n with smoothness, identity and closest-point terms, "
                    "then compatible triangles paired from both sides); nearest_centroid: the same transforms through "
                    "one nearest registered triangle each (a cheaper baseline, not Sumner's). One sparse solve on S_n.");
    spec.input(kReference, "the reference neutral S_n")
        .input(kTargetNeutral, "the target's neutral T_n")
        .input(kTargetExpression, "the target's expression T_e (T_n's topology)")
        .input(kReferenceModel, "landmarks of the reference (markers)")
        .input(kTargetModel, "landmarks of the target (markers)")
        .input(kTruth, "the reference's true expression, when known: adds dt_expression_rms")
        .input(kRegisteredNeutral,
               "S~_n, S_n already registered onto T_n (mesh.register): shared by every expression instead of "
               "registering again")
        .output(kExpression, "S_e: the reference's identity and topology with the target's expression")
        .output(kMetrics,
                "dt_identity_triangles (reference triangles given the identity: degenerate in S~_n, or in no "
                "correspondence pair); original: correspondence_pairs; when it registers: registration_marker_rms, "
                "registration_surface_rms, registration_surface_max, registration_rejected_fraction; with truth: "
                "dt_expression_rms (RMS distance to the truth) and dt_expression_relative (over the truth's RMS "
                "displacement); dt_flipped, dt_max_motion (over the reference's size) and dt_driving_motion (the "
                "target's T_n -> T_e, over its size): the plausibility check");
    return check_params().declare(expression_transfer_params().declare(spec));
  }
  // Run per frame (foreach over target_expression), the registration,
  // correspondence and factorization are built once for all frames.
  std::unique_ptr<const FrameSetup> setup(ComputeContext& ctx) const override { return prepare(ctx); }

  void compute(ComputeContext& ctx) const override {
    std::unique_ptr<const Prepared> own;
    const Prepared* p = dynamic_cast<const Prepared*>(ctx.frame_setup());
    if (!p) own = prepare(ctx), p = own.get();  // one call for one expression
    const ExpressionTransfer& et = p->transfer;
    auto te = ctx.in(kTargetExpression);
    const Eigen::MatrixX3i te_F = triangles_of(te->mesh);
    if (Eigen::Index(te->mesh.n_vertices()) != p->target_vertices || te_F.rows() != p->target_F.rows() || te_F != p->target_F)
      throw std::runtime_error("target_expression has another topology than target_neutral");
    const Eigen::MatrixX3d Te = positions_of(te->mesh);
    const TransferredExpression Se = et.transfer(Te);
    // S_n -> S_e should move about as much as T_n -> T_e does, relative to
    // each face's size; a whole head, another unit or an inverted winding
    // shows as far more motion, a crushed box or flipped triangles.
    const DeformationCheck driving = check_deformation(p->target_F, p->target_V, Te, p->target_size);
    const DeformationCheck made = check_deformation(et.reference().F, et.reference().V, Se.positions, p->reference_size);

    auto m = std::make_shared<Metrics>(p->metrics);
    m->set("dt_identity_triangles", Se.identity_triangles);
    m->set("dt_flipped", made.flipped);
    m->set("dt_max_motion", made.max_motion);
    m->set("dt_driving_motion", driving.max_motion);
    m->set("dt_rms_motion", made.rms_motion);
    m->set("dt_driving_rms_motion", driving.rms_motion);
    apply_verdict(ctx, judge(made, {}, driving), "S_e, the reference with this expression",
                  "a reference that reaches far past the target (a whole head for a face), different units, or an "
                  "inverted winding");
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_from_arrays(et.reference().F, Se.positions, p->reference_uv);
    if (ctx.has(kTruth)) {
      const Eigen::MatrixX3d truth = positions_of(ctx.in(kTruth)->mesh);
      if (truth.rows() != Se.positions.rows()) throw std::runtime_error("truth has another vertex count than reference");
      const double rms = std::sqrt((Se.positions - truth).rowwise().squaredNorm().mean());
      const double motion = std::sqrt((truth - et.reference().V).rowwise().squaredNorm().mean());
      m->set("dt_expression_rms", rms);
      m->set("dt_expression_relative", motion > 0 ? rms / motion : 0.0);
    }
    ctx.out(kExpression, std::move(out));
    ctx.out(kMetrics, std::move(m));
  }

 private:
  struct Prepared : FrameSetup {
    explicit Prepared(ExpressionTransfer t) : transfer(std::move(t)) {}
    ExpressionTransfer transfer;
    Eigen::MatrixX3i target_F;
    Eigen::MatrixX3d target_V;  // T_n
    double reference_size = 0, target_size = 0;  // face_size of the markers: motion compares across units and heads
    Eigen::Index target_vertices = 0;
    Eigen::MatrixXd reference_uv;
    Metrics metrics;  // what every expression reports alike (registration, pairs)
  };

  static std::unique_ptr<const Prepared> prepare(ComputeContext& ctx) {
    auto ref = ctx.in(kReference);
    auto tn = ctx.in(kTargetNeutral);
    Eigen::MatrixX3d registered;
    if (ctx.has(kRegisteredNeutral)) registered = positions_of(ctx.in(kRegisteredNeutral)->mesh);
    else ctx.progress().update(0, 2, "register S_n onto T_n");
    const ExpressionTransferOptions o = expression_transfer_params().read(ctx.params());
    const auto markers =
        marker_pairs(ctx, {"reference_markers", o.reference_markers, kReferenceModel}, {"target_markers", o.target_markers, kTargetModel});
    const ExpressionScheme scheme = expression_scheme(o.scheme);
    const Eigen::MatrixX3i tF = triangles_of(tn->mesh);
    const Eigen::MatrixX3d tV = positions_of(tn->mesh);
    auto p = std::make_unique<Prepared>(ExpressionTransfer({triangles_of(ref->mesh), positions_of(ref->mesh)}, {tF, tV}, scheme,
                                                           markers, std::move(registered)));
    p->target_F = tF;
    p->target_V = tV;
    std::vector<int> on_reference, on_target;
    for (auto [r, t] : markers) on_reference.push_back(r), on_target.push_back(t);
    p->reference_size = face_size(p->transfer.reference().V, on_reference);
    p->target_size = face_size(p->target_V, on_target);
    p->target_vertices = Eigen::Index(tn->mesh.n_vertices());
    p->reference_uv = corner_uvs_of(ref->mesh);
    if (p->transfer.registration()) report_registration(p->metrics, ctx.log(), *p->transfer.registration());
    if (scheme != ExpressionScheme::extended) p->metrics.set("correspondence_pairs", double(p->transfer.correspondence_pairs()));
    ctx.progress().update(1, 2, "solve");
    return p;
  }
};
FURROW_NODE(ExpressionTransferNode);

}  // namespace furrow
