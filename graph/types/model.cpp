#include "graph/types/model.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "graph/registry.h"

namespace furrow {

void Model::hash(Hasher& h) const {
  h.add(kind).add(uint64_t(metadata.size()));
  for (auto& [k, v] : metadata) h.add(k).add(v);
  h.add(bytes);
}

void Model::serialize(BinaryWriter& w) const {
  w.str(kind);
  w.u64(metadata.size());
  for (auto& [k, v] : metadata) { w.str(k); w.str(v); }
  w.str(bytes);
}

std::vector<std::filesystem::path> Model::export_to(const std::filesystem::path& p) const {
  auto stem = p;
  stem.replace_extension();
  auto bin = std::filesystem::path(stem.string() + ".bin"), meta = std::filesystem::path(stem.string() + ".json");
  write_file_atomic(bin, bytes);
  nlohmann::ordered_json j;
  j["kind"] = kind;
  j["bytes"] = bytes.size();
  j["metadata"] = metadata;
  write_file_atomic(meta, j.dump(2) + "\n");
  return {bin, meta};
}

std::string Model::summary() const { return fmt::format("model '{}' ({} bytes)", kind, bytes.size()); }

static ValueTypeInfo model_info() {
  return {"model", 1, "an opaque trained model: bytes plus metadata", [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto m = std::make_shared<Model>();
            m->kind = r.str();
            uint64_t n = r.u64();
            for (uint64_t i = 0; i < n; ++i) {
              std::string k = r.str();
              m->metadata[k] = r.str();
            }
            m->bytes = r.str();
            return m;
          }};
}
FURROW_VALUE_TYPE(model_info);

}  // namespace furrow
