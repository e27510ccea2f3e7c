#include "nodes/values/face_model_value.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "nodes/values/mesh.h"

namespace furrow {

void FaceModelValue::serialize(BinaryWriter& w) const {
  w.str(model.name);
  w.str(model.units);
  w.f64(model.identity_sigma);
  Mesh neutral;
  neutral.mesh = model.neutral;
  neutral.serialize(w);
  write_eigen(w, model.identity_modes);
  write_eigen(w, model.expression_deltas);
  w.u64(model.identity_names.size());
  for (auto& s : model.identity_names) w.str(s);
  w.u64(model.expression_names.size());
  for (auto& s : model.expression_names) w.str(s);
  w.pod_vector(model.landmarks);
}

void FaceModelValue::hash(Hasher& h) const {
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

size_t FaceModelValue::byte_size() const {
  return sizeof(*this) + size_t(model.identity_modes.size() + model.expression_deltas.size()) * sizeof(double) +
         model.n_vertices() * 200;
}

std::vector<std::filesystem::path> FaceModelValue::export_to(const std::filesystem::path& p) const {
  auto stem = p;
  stem.replace_extension();
  Mesh neutral;
  neutral.mesh = model.neutral;
  auto files = neutral.export_to(stem.string() + ".obj");
  nlohmann::ordered_json j;
  j["name"] = model.name;
  j["units"] = model.units;
  j["vertices"] = model.n_vertices();
  j["faces"] = model.neutral.n_faces();
  j["identity_modes"] = model.identity_names;
  j["expressions"] = model.expression_names;
  j["landmarks"] = model.landmarks;
  j["identity_sigma"] = model.identity_sigma;
  const std::filesystem::path meta = stem.string() + ".json";
  write_file_atomic(meta, j.dump(2) + "\n");
  files.push_back(meta);
  return files;
}

std::string FaceModelValue::summary() const {
  return fmt::format("face model '{}': {} vertices, {} identity modes, {} expressions, {} landmarks", model.name,
                     model.n_vertices(), model.n_identity_modes(), model.n_expressions(), model.landmarks.size());
}

static ValueTypeInfo face_model_info() {
  return {FaceModelValue::kType, 1,
          "a linear face model: neutral mesh with UVs, identity modes, named expression deltas, landmarks, units",
          [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto v = std::make_shared<FaceModelValue>();
            FaceModel& m = v->model;
            m.name = r.str();
            m.units = r.str();
            m.identity_sigma = r.f64();
            auto mesh = value_cast<Mesh>(Registry::global().deserialize("mesh", Registry::global().value_type_version("mesh"), r));
            if (!mesh) throw CorruptData("face model: neutral mesh unreadable");
            m.neutral = mesh->mesh;
            m.identity_modes = read_eigen(r);
            m.expression_deltas = read_eigen(r);
            for (uint64_t i = 0, n = r.u64(); i < n; ++i) m.identity_names.push_back(r.str());
            for (uint64_t i = 0, n = r.u64(); i < n; ++i) m.expression_names.push_back(r.str());
            m.landmarks = r.pod_vector<int>();
            try {
              m.check();
            } catch (const std::exception& e) {
              throw CorruptData(e.what());
            }
            return v;
          }};
}
FURROW_VALUE_TYPE(face_model_info);

}  // namespace furrow
