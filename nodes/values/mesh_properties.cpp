#include "nodes/values/mesh_properties.h"

#include <fmt/format.h>

#include <stdexcept>

#include "base/geometry/mesh_arrays.h"

namespace furrow {

Eigen::VectorXd frame_scalar_property(const Sequence& frames, size_t i, const std::string& name, const std::string& port) {
  try {
    return scalar_property(*frames.item<Mesh>(i), name);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("input '{}' frame {}: {}", port, i, e.what()));
  }
}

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

Mesh remeshed(const Mesh& in, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv,
              const Eigen::SparseMatrix<double>& property_map) {
  if (property_map.rows() != V.rows() || property_map.cols() != Eigen::Index(in.mesh.n_vertices()))
    throw std::invalid_argument(fmt::format("the property map is {} × {} for {} new and {} old vertices", property_map.rows(),
                                            property_map.cols(), V.rows(), in.mesh.n_vertices()));
  Mesh out;
  out.mesh = mesh_from_arrays(F, V, corner_uv);
  TriMesh& m = out.mesh;
  for (const auto& [name, h] : in.scalar_props) {
    Eigen::VectorXd d(Eigen::Index(in.mesh.n_vertices()));
    for (auto v : in.mesh.vertices()) d[v.idx()] = in.mesh.property(h, v);
    const Eigen::VectorXd r = property_map * d;
    auto oh = out.add_scalar_property(name);
    for (auto v : m.vertices()) m.property(oh, v) = r[v.idx()];
  }
  for (const auto& [name, h] : in.vector_props) {
    Eigen::MatrixXd d(Eigen::Index(in.mesh.n_vertices()), 3);
    for (auto v : in.mesh.vertices())
      for (int c = 0; c < 3; ++c) d(v.idx(), c) = in.mesh.property(h, v)[c];
    const Eigen::MatrixXd r = property_map * d;
    auto oh = out.add_vector_property(name);
    for (auto v : m.vertices()) m.property(oh, v) = OpenMesh::Vec3d(r(v.idx(), 0), r(v.idx(), 1), r(v.idx(), 2));
  }
  return out;
}

}  // namespace furrow
