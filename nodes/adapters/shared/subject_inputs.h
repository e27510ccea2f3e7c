#pragma once
// The subject and expression a face node shows: the `identity` and
// `expression` vector inputs, else its `identity` (floats) and `expressions`
// (name=weight) params, given here from its options. Shared by face.instance
// and face.wrinkles, which declare these two inputs with these handles.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "graph/api/node.h"
#include "graph/api/types/matrix.h"
#include "nodes/stages/face_model/face_model.h"

namespace furrow {

inline constexpr OptionalIn<Vector> kIdentityWeights{"identity"};
inline constexpr OptionalIn<Vector> kExpressionWeights{"expression"};

void subject_and_expression(const ComputeContext& ctx, const FaceModel& model, const std::vector<double>& identity,
                            const std::vector<std::string>& expressions, Eigen::VectorXd& w_id, Eigen::VectorXd& w_exp);

}  // namespace furrow
