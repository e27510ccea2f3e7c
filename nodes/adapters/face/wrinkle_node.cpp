// face.wrinkles: ground-truth wrinkles of one subject and expression.
#include <fmt/format.h>

#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/matrix.h"
#include "nodes/values/mesh.h"
#include "nodes/adapters/shared/subject_inputs.h"
#include "nodes/values/face_model_value.h"
#include "nodes/stages/wrinkles/skin_layout.h"
#include "nodes/adapters/shared/wrinkle_node_params.h"
#include "nodes/values/mesh_properties.h"
#include "base/geometry/mesh_arrays.h"

namespace furrow {
namespace {

// face.wrinkles' own params, before the generator's (wrinkle_params()).
struct WrinkleSubjectOptions {
  std::vector<double> identity;
  std::vector<std::string> expressions;
  double age = kReferenceAge;
};

const ParamBinding<WrinkleSubjectOptions>& wrinkle_subject_params() {
  using O = WrinkleSubjectOptions;
  static const auto b =
      ParamBinding<O>()
          .add("identity", &O::identity, "identity weights when the identity input is unconnected")
          .add("expressions", &O::expressions, "expression weights as name=weight when the expression input is unconnected")
          .add("age", &O::age, "the subject's age in years (deeper, more and finer-lined skin with age)", 10, 95);
  return b;
}

}  // namespace

class WrinkleNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr OptionalIn<Scalar> kAge{"age"};
  static constexpr Out<Mesh> kCoarse{"coarse"};
  static constexpr Out<Mesh> kDetailed{"detailed"};

 public:
  static NodeSpec describe() {
    NodeSpec s("face.wrinkles", std::string("4.") + kWrinkleModelVersion,
               "Strain-driven ground-truth wrinkles for a subject performing an expression: furrows across the "
               "compression between the subject's neutral and expression faces, irregular along their lines, one "
               "crease in the nasolabial folds, with identity-dependent wavelength, depth, sharpness, asymmetry and "
               "pattern, deepening with age, plus static fine detail that grows with age.");
    s.input(kModel, "the face model")
        .input(kIdentityWeights, "identity weights (default: the identity param)")
        .input(kExpressionWeights, "expression weights (default: the expressions param)")
        .input(kAge, "the subject's age in years (default: the age param)")
        .output(kCoarse, "the expression face, with per-vertex 'displacement' and 'compression'")
        .output(kDetailed, "the expression face moved along its normals by the displacement");
    return wrinkle_params().declare(wrinkle_subject_params().declare(s));
  }
  void compute(ComputeContext& ctx) const override {
    auto m = ctx.in(kModel);
    const FaceModel& fm = m->model;
    Eigen::VectorXd w_id, w_exp;
    const WrinkleSubjectOptions subject = wrinkle_subject_params().read(ctx.params());
    subject_and_expression(ctx, fm, subject.identity, subject.expressions, w_id, w_exp);
    const WrinkleParams wp = wrinkle_params().read(ctx.params());
    const double age = ctx.has(kAge) ? ctx.in(kAge)->value : subject.age;
    if (!(age >= 0 && age <= 150)) throw std::runtime_error(fmt::format("input 'age' is {}, not a person's age in years", age));
    const Eigen::MatrixX3d neutral = identity_face(fm, w_id), expr = expression_face(fm, w_id, w_exp);
    WrinkleFields fields;
    const Eigen::VectorXd disp =
        strain_wrinkles(fm.neutral, neutral, expr, wp,
                        subject_traits(w_id, wp.subject_variation, age), &fields, skin_layout(fm),
                        expression_face(fm, Eigen::VectorXd(), w_exp));
    auto coarse = std::make_shared<Mesh>();
    coarse->mesh = mesh_with_positions(fm.neutral, expr);
    auto hd = coarse->add_scalar_property("displacement"), hc = coarse->add_scalar_property("compression");
    for (auto v : coarse->mesh.vertices()) {
      coarse->mesh.property(hd, v) = disp[v.idx()];
      coarse->mesh.property(hc, v) = fields.compression[v.idx()];
    }
    auto detailed = std::make_shared<Mesh>();
    detailed->mesh = mesh_with_positions(fm.neutral, displace_along_normals(fm.neutral, expr, disp));
    ctx.out(kCoarse, std::move(coarse));
    ctx.out(kDetailed, std::move(detailed));
  }
};
FURROW_NODE(WrinkleNode);

}  // namespace furrow
