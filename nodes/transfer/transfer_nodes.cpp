// transfer.expression: the reference face takes on a target's expression
// (paper 6.1, Eq. 11, Fig. 5): the extended scheme or Sumner's original.
#include <fmt/format.h>

#include <cmath>

#include "graph/registry.h"
#include "graph/types/mesh.h"
#include "graph/types/metrics.h"
#include "nodes/face_model/face_model_value.h"
#include "nodes/mesh_io/mesh_arrays.h"
#include "nodes/registration/marker_params.h"
#include "nodes/transfer/expression_transfer.h"

namespace furrow {

class ExpressionTransferNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("transfer.expression", "1",
                    "Gives the reference neutral S_n the expression of a target of another topology (T_n -> T_e). "
                    "scheme extended (the paper's Eq. 11): S_n registered onto T_n (NICP), its surface points carried "
                    "onto T_e (same mesh as T_n), the per-triangle transforms between the two applied one to one to "
                    "S_n's own triangles; scheme original (Sumner & Popovic): T_n -> T_e transforms given to S_n's "
                    "triangles through a nearest-centroid triangle correspondence. One sparse solve on S_n.")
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
        .output("metrics", "metrics", "registration_marker_rms, registration_surface_rms (when it registers), and dt_expression_rms "
                                      "(RMS distance to the truth) with dt_expression_relative (over the truth's RMS displacement)")
        .param_string("scheme", "extended", "extended (Eq. 11) | original (Sumner & Popovic)")
        .param_floats("reference_markers", {}, "reference vertex indices (empty: the reference model's landmarks)")
        .param_floats("target_markers", {}, "target vertex indices (empty: the target model's landmarks)");
  }
  void compute(ComputeContext& ctx) const override {
    const std::string scheme = ctx.params().get_string("scheme");
    if (scheme != "extended" && scheme != "original")
      throw std::runtime_error("transfer.expression: scheme '" + scheme + "' is neither 'extended' nor 'original'");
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

    Registration reg;
    if (ctx.has_input("registered_neutral")) {
      reg.positions = positions_of(ctx.in<Mesh>("registered_neutral")->mesh);
      if (reg.positions.rows() != S.V.rows())
        throw std::runtime_error(fmt::format("transfer.expression: registered_neutral has {} vertices, the reference {}",
                                             reg.positions.rows(), S.V.rows()));
    } else {
      ctx.progress().update(0, 3, "register S_n onto T_n");
      reg = register_nonrigid(S.F, S.V, Tn.F, Tn.V, markers);
    }
    ctx.check_cancelled();
    ctx.progress().update(1, 3, "carry onto T_e, factorize");
    const Eigen::MatrixX3d Se_registered = carry_surface_points(Tn.F, Tn.V, reg.positions, Te);
    const DeformationTransfer dt(S.F, S.V);
    ctx.progress().update(2, 3, "solve");
    const Eigen::MatrixX3d Se =
        scheme == "extended"
            ? extended_transfer(dt, S, reg.positions, Se_registered)
            : original_transfer(dt, S, Tn, Te, triangle_correspondence(S.F, reg.positions, Tn), reg.positions, Se_registered);
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_from_arrays(S.F, Se, corner_uvs_of(ref->mesh));
    auto m = std::make_shared<Metrics>();
    if (!ctx.has_input("registered_neutral")) {
      m->set("registration_marker_rms", reg.report.marker_rms);
      m->set("registration_surface_rms", reg.report.surface_rms);
    }
    if (ctx.has_input("truth")) {
      const Eigen::MatrixX3d truth = positions_of(ctx.in<Mesh>("truth")->mesh);
      if (truth.rows() != Se.rows()) throw std::runtime_error("transfer.expression: truth has another vertex count than reference");
      const double rms = std::sqrt((Se - truth).rowwise().squaredNorm().mean());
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
