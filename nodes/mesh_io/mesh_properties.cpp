#include "nodes/mesh_io/mesh_properties.h"

#include <fmt/format.h>

#include <stdexcept>

namespace furrow {

Eigen::VectorXd scalar_property(const Mesh& mesh, const std::string& name) {
  auto it = mesh.scalar_props.find(name);
  if (it == mesh.scalar_props.end()) {
    std::string known;
    for (auto& [n, _] : mesh.scalar_props) known += (known.empty() ? "" : ", ") + n;
    throw std::runtime_error(
        fmt::format("the mesh has no scalar property '{}' (it has: {})", name, known.empty() ? "none" : known));
  }
  Eigen::VectorXd out(Eigen::Index(mesh.mesh.n_vertices()));
  for (auto v : mesh.mesh.vertices()) out[v.idx()] = mesh.mesh.property(it->second, v);
  return out;
}

}  // namespace furrow
