// transfer.expression: the reference face takes on a target's expression
// (paper 6.1, Eq. 11, Fig. 5): the extended scheme or Sumner's original.
#include <fmt/format.h>

#include <cmath>

#include "graph/registry.h"
#include "nodes/values/mesh.h"
#include "graph/types/metrics.h"
#include "nodes/face_model/face_model_value.h"
#include "base/mesh_arrays.h"
#include "nodes/registration/marker_params.h"
#include "nodes/registration/registration_metrics.h"
#include "nodes/transfer/expression_transfer.h"
#include "nodes/transfer/sumner_correspondence.h"

namespace furrow {

class ExpressionTransferNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("transfer.expression", "2",
                    "Gives the reference neutral S_n the expression of a target of another topology (T_n -> T_e). "
                    "scheme extended (the paper's Eq. 11): S_n registered onto T_n (NICP: S~_n), carried onto T_e with "
                    "the target's own triangle motion (S~_e: the same points, so S~_n -> S~_e is the expression alone), "
                    "the per-triangle transforms between the two applied one to one to S_n's own triangles; scheme "
                    "original (Sumner & Popovic 2004): the T_n -> T_e transforms given to S_n's triangles through "
                    "Sumner's correspondence (T_n deformed onto S_n with smoothness, identity and closest-point terms, "
                    "then compatible triangles paired from both sides); nearest_centroid: the same transforms through "
                    "one nearest registered triangle each (a cheaper baseline, not Sumner's). One sparse solve on S_n.")
        .input("reference", "mesh", "the reference neutral S_n")
        .input("target_neutral", "mesh", "the target's neutral T_n")
        .input("target_expression", "mesh", "the target's expression T_e (T_n's topology)")
        .input("reference_model", "face_model", "landmarks of the reference (markers)", true)
        .input("target_model", "face_model", "landmarks of the target (markers)", true)
        .input("truth", "mesh", "the reference's true expression, when known: adds dt_expression_rms", true)
        .input("registered_neutral", "mesh",
               "S~_n, S_n already registered onto T_n (mesh.register): shared by every expression instead of "
               "registering again",
               true)
        .output("expression", "mesh", "S_e: the reference's identity and topology with the target's expression")
        .output("metrics", "metrics",
                "dt_identity_triangles (reference triangles given the identity: degenerate in S~_n, or in no "
                "correspondence pair); original: correspondence_pairs; when it registers: registration_marker_rms, "
                "registration_surface_rms, registration_surface_max, registration_rejected_fraction; with truth: "
                "dt_expression_rms (RMS distance to the truth) and dt_expression_relative (over the truth's RMS "
                "displacement)")
        .param_choice("scheme", "extended", {"extended", "original", "nearest_centroid"},
                      "extended (Eq. 11) | original (Sumner & Popovic's correspondence) | nearest_centroid (baseline)")
        .param_floats("reference_markers", {}, "reference vertex indices (empty: the reference model's landmarks)")
        .param_floats("target_markers", {}, "target vertex indices (empty: the target model's landmarks)");
  }
  void compute(ComputeContext& ctx) const override {
    const std::string scheme = ctx.params().get_string("scheme");
    auto ref = ctx.in<Mesh>("reference");
    auto tn = ctx.in<Mesh>("target_neutral");
    auto te = ctx.in<Mesh>("target_expression");
    const auto markers =
        marker_pairs(ctx, "transfer.expression", "reference_markers", "reference_model", "target_markers", "target_model");
    const MeshArrays S{triangles_of(ref->mesh), positions_of(ref->mesh)};
    const MeshArrays Tn{triangles_of(tn->mesh), positions_of(tn->mesh)};
    const Eigen::MatrixX3d Te = positions_of(te->mesh);
    if (Te.rows() != Tn.V.rows() || triangles_of(te->mesh) != Tn.F)
      throw std::runtime_error("transfer.expression: target_expression has another topology than target_neutral");

    auto m = std::make_shared<Metrics>();
    Registration reg;
    if (ctx.has_input("registered_neutral")) {
      reg.positions = positions_of(ctx.in<Mesh>("registered_neutral")->mesh);
      if (reg.positions.rows() != S.V.rows())
        throw std::runtime_error(fmt::format("transfer.expression: registered_neutral has {} vertices, the reference {}",
                                             reg.positions.rows(), S.V.rows()));
    } else {
      ctx.progress().update(0, 3, "register S_n onto T_n");
      reg = register_nonrigid(S.F, S.V, Tn.F, Tn.V, markers);
      report_registration(*m, ctx.log(), reg.report);
    }
    ctx.check_cancelled();
    ctx.progress().update(1, 3, "carry onto T_e, factorize");
    const Eigen::MatrixX3d Se_registered = registered_expression(Tn, Te, reg.positions);
    TransferredExpression Se;
    if (scheme == "extended") {
      const DeformationTransfer dt(S.F, S.V);
      ctx.progress().update(2, 3, "solve");
      Se = extended_transfer(dt, S, reg.positions, Se_registered);
    } else {
      TrianglePairs pairs;
      if (scheme == "original") {
        // Sumner's correspondence deforms the transforms' source (T_n) onto
        // the reference; its pairs come back as (target, reference).
        std::vector<std::pair<int, int>> target_to_reference;
        for (auto [r, t] : markers) target_to_reference.emplace_back(t, r);
        for (auto [t, r] : sumner_correspondence(Tn.F, Tn.V, S.F, S.V, target_to_reference).pairs) pairs.emplace_back(r, t);
      } else {
        pairs = nearest_centroid_correspondence(S.F, reg.positions, Tn);
      }
      m->set("correspondence_pairs", double(pairs.size()));
      const DeformationTransfer dt(S.F, S.V, {}, correspondence_weights(pairs, int(S.F.rows())));
      ctx.progress().update(2, 3, "solve");
      Se = correspondence_transfer(dt, S, Tn, Te, pairs, reg.positions, Se_registered);
    }
    m->set("dt_identity_triangles", Se.identity_triangles);
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_from_arrays(S.F, Se.positions, corner_uvs_of(ref->mesh));
    if (ctx.has_input("truth")) {
      const Eigen::MatrixX3d truth = positions_of(ctx.in<Mesh>("truth")->mesh);
      if (truth.rows() != Se.positions.rows())
        throw std::runtime_error("transfer.expression: truth has another vertex count than reference");
      const double rms = std::sqrt((Se.positions - truth).rowwise().squaredNorm().mean());
      const double motion = std::sqrt((truth - S.V).rowwise().squaredNorm().mean());
      m->set("dt_expression_rms", rms);
      m->set("dt_expression_relative", motion > 0 ? rms / motion : 0.0);
    }
    ctx.out("expression", std::move(out));
    ctx.out("metrics", std::move(m));
  }
};
FURROW_NODE(ExpressionTransferNode);

}  // namespace furrow
