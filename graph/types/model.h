#pragma once
// An opaque trained model: serialized bytes (e.g. a TorchScript archive)
// plus string metadata. The engine never looks inside; learning stages fill it.
#include <map>
#include <string>

#include "graph/value.h"

namespace furrow {

struct Model final : Value {
  std::string kind;                              // e.g. "vae", "wen"
  std::map<std::string, std::string> metadata;   // hyper-parameters, shapes, training stats
  std::string bytes;

  std::string type_name() const override { return "model"; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + bytes.size() + metadata.size() * 64; }
  // NAME.bin (the bytes) and NAME.json (kind and metadata)
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
