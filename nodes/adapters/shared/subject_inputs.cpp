#include "nodes/adapters/shared/subject_inputs.h"

namespace furrow {

void subject_and_expression(const ComputeContext& ctx, const FaceModel& model, const std::vector<double>& identity,
                            const std::vector<std::string>& expressions, Eigen::VectorXd& w_id, Eigen::VectorXd& w_exp) {
  if (auto v = ctx.in(kIdentityWeights))
    w_id = v->value;
  else
    w_id = Eigen::Map<const Eigen::VectorXd>(identity.data(), Eigen::Index(identity.size()));
  if (auto v = ctx.in(kExpressionWeights)) w_exp = v->value;
  else
    w_exp = expression_weights(model, expressions);
}

}  // namespace furrow
