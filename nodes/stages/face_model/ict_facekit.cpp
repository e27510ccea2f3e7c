#include "nodes/stages/face_model/ict_facekit.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/mesh_io/obj_reader.h"

namespace furrow {
namespace fs = std::filesystem;

namespace {

Eigen::VectorXd read_positions(const fs::path& file, size_t keep, size_t expected) {
  MeshReadOptions o;
  o.keep_vertices = keep;
  const TriMesh m = read_obj(file, o);
  if (m.n_vertices() != expected)
    throw std::runtime_error(fmt::format("{}: has {} vertices, the neutral mesh has {}", file.string(), m.n_vertices(),
                                         expected));
  return stacked_of(positions_of(m));  // a column of the model being built
}

}  // namespace

FaceModel load_ict_facekit(const fs::path& folder, const IctOptions& opt) {
  const fs::path index_file = folder / "vertex_indices.json";
  if (!fs::is_directory(folder)) throw std::runtime_error(folder.string() + ": not a folder (an ICT-FaceKit FaceXModel folder)");
  std::ifstream in(index_file);
  if (!in) throw std::runtime_error(index_file.string() + ": cannot open (is this an ICT-FaceKit FaceXModel folder?)");
  nlohmann::json index;
  try {
    in >> index;
  } catch (const std::exception& e) {
    throw std::runtime_error(index_file.string() + ": not valid JSON: " + e.what());
  }

  FaceModel model;
  model.name = "ict-facekit";
  model.units = "cm";
  MeshReadOptions o;
  o.keep_vertices = opt.face_region_vertices;
  model.neutral = read_obj(folder / "generic_neutral_mesh.obj", o);
  const size_t nv = model.neutral.n_vertices();
  const Eigen::VectorXd neutral = stacked_of(positions_of(model.neutral));

  std::vector<Eigen::VectorXd> ids;
  for (int k = 0; k < opt.identities; ++k) {
    const fs::path f = folder / fmt::format("identity{:03d}.obj", k);
    if (!fs::exists(f)) {
      if (k == 0) throw std::runtime_error(f.string() + ": missing (no identity modes)");
      break;  // fewer identities than asked for: use those present
    }
    ids.push_back(read_positions(f, opt.face_region_vertices, nv) - neutral);
    model.identity_names.push_back(fmt::format("identity{:03d}", k));
  }
  model.identity_modes.resize(Eigen::Index(3 * nv), Eigen::Index(ids.size()));
  for (size_t k = 0; k < ids.size(); ++k) model.identity_modes.col(Eigen::Index(k)) = ids[k];

  std::vector<std::string> names = opt.expressions;
  if (names.empty()) {
    if (!index.contains("expressions")) throw std::runtime_error(index_file.string() + ": no 'expressions' list");
    names = index["expressions"].get<std::vector<std::string>>();
  }
  model.expression_deltas.resize(Eigen::Index(3 * nv), Eigen::Index(names.size()));
  for (size_t e = 0; e < names.size(); ++e) {
    const fs::path f = folder / (names[e] + ".obj");
    if (!fs::exists(f)) throw std::runtime_error(f.string() + ": missing (expression '" + names[e] + "')");
    model.expression_deltas.col(Eigen::Index(e)) = read_positions(f, opt.face_region_vertices, nv) - neutral;
  }
  model.expression_names = names;

  if (index.contains("idx_to_landmark_verts")) model.landmarks = index["idx_to_landmark_verts"].get<std::vector<int>>();
  // Upstream's sample identity coefficients lie within about ±1.5.
  model.identity_sigma = 0.6;
  model.check();
  return model;
}

}  // namespace furrow
