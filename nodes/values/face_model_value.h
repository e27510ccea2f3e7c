#pragma once
// The "face_model" value: a FaceModel flowing between nodes.
#include "graph/api/node.h"
#include "graph/api/value.h"
#include "nodes/stages/face_model/face_model.h"

namespace furrow {

struct FaceModelValue final : Value {
  FaceModel model;
  FaceModelValue() = default;
  explicit FaceModelValue(FaceModel m) : model(std::move(m)) {}
  static constexpr const char* kType = "face_model";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // NAME.obj (the neutral mesh) and NAME.json (names, landmarks, units, counts)
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
