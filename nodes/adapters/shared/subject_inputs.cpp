#include "nodes/adapters/shared/subject_inputs.h"

namespace furrow {

void subject_and_expression(const ComputeContext& ctx, const FaceModel& model, Eigen::VectorXd& w_id, Eigen::VectorXd& w_exp) {
  if (auto v = ctx.in(kIdentityWeights)) {
    w_id = v->value;
  } else {
    auto& p = ctx.params().get_floats("identity");
    w_id = Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size()));
  }
  if (auto v = ctx.in(kExpressionWeights)) w_exp = v->value;
  else w_exp = expression_weights(model, ctx.params().get_strings("expressions"));
}

}  // namespace furrow
