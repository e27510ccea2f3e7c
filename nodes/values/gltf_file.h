#pragma once
// A glTF 2.0 binary file (GLB) a node made: the wrinkled animation for
// engines and DCC tools (nodes/stages/mesh_io/gltf_writer.h). The value keeps the
// file's bytes, so the cache and the export copy them unchanged. Exports as
// NAME.glb.
#include <filesystem>
#include <string>

#include "graph/api/value.h"

namespace furrow {

struct GltfFile final : Value {
  int frames = 0;          // the clip's keyframes (1: a still)
  long vertices = 0;       // the mesh's vertices (before glTF's splits at UV seams)
  std::string glb;         // the whole file

  static constexpr const char* kType = "gltf";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + glb.size(); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
