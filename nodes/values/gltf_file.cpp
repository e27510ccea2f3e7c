#include "nodes/values/gltf_file.h"

#include <fmt/format.h>

#include "graph/api/registry.h"

namespace furrow {

void GltfFile::hash(Hasher& h) const { h.add(int64_t(frames)).add(int64_t(vertices)).add(std::string_view(glb)); }

void GltfFile::serialize(BinaryWriter& w) const {
  w.i64(frames);
  w.i64(vertices);
  w.str(glb);
}

std::vector<std::filesystem::path> GltfFile::export_to(const std::filesystem::path& p) const {
  auto file = with_default_extension(p, ".glb");
  if (file.extension() != ".glb") throw std::runtime_error("a glTF value exports as .glb, not '" + file.extension().string() + "'");
  write_file_atomic(file, glb);
  return {file};
}

std::string GltfFile::summary() const {
  return fmt::format("glTF binary, {} vertices, {} frame(s) ({} KB)", vertices, frames, glb.size() / 1024);
}

static ValueTypeInfo gltf_info() {
  return {GltfFile::kType, 1, "a glTF 2.0 binary file (GLB: a mesh with morph targets and a clip), exported as .glb",
          [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto v = std::make_shared<GltfFile>();
            v->frames = int(r.i64());
            v->vertices = long(r.i64());
            v->glb = r.str();
            if (v->frames < 0 || v->vertices < 0 || v->glb.size() < 12 || v->glb.compare(0, 4, "glTF") != 0)
              throw CorruptData("glTF value header is invalid");
            return v;
          }};
}
FURROW_VALUE_TYPE(gltf_info);

}  // namespace furrow
