#pragma once
// The "bilinear_model" value: a BilinearModel flowing between nodes.
#include "graph/api/value.h"
#include "nodes/stages/bilinear/bilinear_model.h"

namespace furrow {

struct BilinearModelValue final : Value {
  BilinearModel model;
  std::vector<int> landmarks;  // marker vertices carried from the face model
  std::string units;
  static constexpr const char* kType = "bilinear_model";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // NAME.json: sizes, Gram eigenvalues and the factor matrices (the core, 3V×K_id·K_exp, stays in the cache).
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
