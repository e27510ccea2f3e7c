#include "runner/report/mesh_preview.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "base/io/atomic_file.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/values/mesh.h"
#include "runner/report/base64.h"

namespace furrow::report {

namespace {

void add_triangles(const TriMesh& m, MeshPreview& p) {
  for (auto f : m.faces()) {
    int k = 0;
    uint32_t tri[3] = {0, 0, 0};
    for (auto v : m.fv_range(f)) {
      if (k < 3) tri[k] = uint32_t(v.idx());
      ++k;
    }
    if (k == 3) p.indices.insert(p.indices.end(), tri, tri + 3);
  }
}

void add_positions(const TriMesh& m, MeshPreview& p) {
  p.positions.reserve(m.n_vertices() * 3);
  for (auto v : m.vertices())
    for (int k = 0; k < 3; ++k) p.positions.push_back(float(m.point(v)[k]));
}

// The displacement a viewer colours by: the transfer's 'wrinkle', else a
// synthesized face's 'displacement'.
const char* const kWrinkleNames[] = {"wrinkle", "displacement"};

}  // namespace

MeshPreview preview_of(const Mesh& mesh) {
  MeshPreview p;
  add_positions(mesh.mesh, p);
  add_triangles(mesh.mesh, p);
  for (const char* name : kWrinkleNames)
    if (auto it = mesh.scalar_props.find(name); it != mesh.scalar_props.end()) {
      for (auto v : mesh.mesh.vertices()) p.wrinkle.push_back(float(mesh.mesh.property(it->second, v)));
      p.wrinkle_name = name;
      break;
    }
  if (auto it = mesh.vector_props.find("coarse"); it != mesh.vector_props.end())
    for (auto v : mesh.mesh.vertices())
      for (int k = 0; k < 3; ++k) p.coarse.push_back(float(mesh.mesh.property(it->second, v)[k]));
  return p;
}

MeshPreview preview_of_file(const std::filesystem::path& file) {
  VertexScalars extra;
  const TriMesh m = read_mesh(file, {}, nullptr, &extra);
  MeshPreview p;
  add_positions(m, p);
  add_triangles(m, p);
  for (const char* name : kWrinkleNames)
    if (auto it = extra.find(name); it != extra.end() && it->second.size() == m.n_vertices()) {
      for (double d : it->second) p.wrinkle.push_back(float(d));
      p.wrinkle_name = name;
      break;
    }
  auto x = extra.find("coarse_x"), y = extra.find("coarse_y"), z = extra.find("coarse_z");
  if (x != extra.end() && y != extra.end() && z != extra.end() && x->second.size() == m.n_vertices() &&
      y->second.size() == m.n_vertices() && z->second.size() == m.n_vertices())
    for (size_t i = 0; i < m.n_vertices(); ++i)
      p.coarse.insert(p.coarse.end(), {float(x->second[i]), float(y->second[i]), float(z->second[i])});
  return p;
}

void write_preview_script(const MeshPreview& p, const std::string& id, const std::filesystem::path& file) {
  nlohmann::json j;
  j["vertices"] = p.vertices();
  j["faces"] = p.faces();
  j["positions"] = base64(p.positions.data(), p.positions.size() * sizeof(float));
  j["indices"] = base64(p.indices.data(), p.indices.size() * sizeof(uint32_t));
  if (!p.wrinkle.empty()) {
    j["wrinkle"] = base64(p.wrinkle.data(), p.wrinkle.size() * sizeof(float));
    j["wrinkle_name"] = p.wrinkle_name;
    float amp = 0;
    for (float d : p.wrinkle)
      if (std::isfinite(d)) amp = std::max(amp, std::abs(d));
    j["wrinkle_max"] = amp;
  }
  if (!p.coarse.empty()) j["coarse"] = base64(p.coarse.data(), p.coarse.size() * sizeof(float));
  write_file_atomic(file, fmt::format("furrowMesh({}, {});\n", nlohmann::json(id).dump(), j.dump()));
}

}  // namespace furrow::report
