#pragma once
// Triangle meshes on OpenMesh, double precision, with per-corner UVs (halfedge
// texture coordinates, so UV seams survive) and named per-vertex properties
// held as OpenMesh property handles.
#include <map>
#include <string>

#include "base/geometry/tri_mesh.h"
#include "graph/api/value.h"

namespace furrow {

struct Mesh final : Value {
  TriMesh mesh;
  // Names of the per-vertex properties this value carries, with their handles.
  std::map<std::string, OpenMesh::VPropHandleT<double>> scalar_props;
  std::map<std::string, OpenMesh::VPropHandleT<OpenMesh::Vec3d>> vector_props;

  Mesh() = default;
  Mesh(const Mesh& o);
  Mesh& operator=(const Mesh&) = delete;

  bool has_uvs() const { return mesh.has_halfedge_texcoords2D(); }
  OpenMesh::VPropHandleT<double> add_scalar_property(const std::string& name);
  OpenMesh::VPropHandleT<OpenMesh::Vec3d> add_vector_property(const std::string& name);
  void remove_vector_property(const std::string& name);  // none of that name: nothing to do

  static constexpr const char* kType = "mesh";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // .obj (default, with per-corner vt) or binary .ply (with the properties)
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
