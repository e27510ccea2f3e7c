#pragma once
// The "face_model" value: a FaceModel flowing between nodes.
#include "graph/node.h"
#include "graph/value.h"
#include "nodes/face_model/face_model.h"

namespace furrow {

struct FaceModelValue final : Value {
  FaceModel model;
  FaceModelValue() = default;
  explicit FaceModelValue(FaceModel m) : model(std::move(m)) {}
  std::string type_name() const override { return "face_model"; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // NAME.obj (the neutral mesh) and NAME.json (names, landmarks, units, counts)
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// The subject and expression a node works on: the optional `identity` /
// `expression` vector inputs, else the `identity` (floats) and `expressions`
// (name=weight) params. Shared by face.instance and face.wrinkles.
void subject_and_expression(const ComputeContext& ctx, const FaceModel& model, Eigen::VectorXd& w_id,
                            Eigen::VectorXd& w_exp);

}  // namespace furrow
