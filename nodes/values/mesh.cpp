#include "nodes/values/mesh.h"

#include <fmt/format.h>

#include "graph/api/registry.h"
#include "nodes/stages/mesh_io/mesh_file.h"

namespace furrow {

Mesh::Mesh(const Mesh& o) : Value(), mesh(o.mesh), scalar_props(o.scalar_props), vector_props(o.vector_props) {
  // OpenMesh copies properties with the mesh, and handles are indices, so
  // the copied handles stay valid on the copy.
}

OpenMesh::VPropHandleT<double> Mesh::add_scalar_property(const std::string& name) {
  auto it = scalar_props.find(name);
  if (it != scalar_props.end()) return it->second;
  OpenMesh::VPropHandleT<double> h;
  mesh.add_property(h, name);
  scalar_props[name] = h;
  return h;
}

OpenMesh::VPropHandleT<OpenMesh::Vec3d> Mesh::add_vector_property(const std::string& name) {
  auto it = vector_props.find(name);
  if (it != vector_props.end()) return it->second;
  OpenMesh::VPropHandleT<OpenMesh::Vec3d> h;
  mesh.add_property(h, name);
  vector_props[name] = h;
  return h;
}

void Mesh::remove_vector_property(const std::string& name) {
  auto it = vector_props.find(name);
  if (it == vector_props.end()) return;
  mesh.remove_property(it->second);
  vector_props.erase(it);
}

void Mesh::serialize(BinaryWriter& w) const {
  w.u64(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    auto p = mesh.point(v);
    w.f64(p[0]); w.f64(p[1]); w.f64(p[2]);
  }
  w.u64(mesh.n_faces());
  for (auto f : mesh.faces())
    for (auto v : mesh.fv_range(f)) w.u32(uint32_t(v.idx()));
  w.u8(has_uvs() ? 1 : 0);
  if (has_uvs())
    for (auto f : mesh.faces())
      for (auto h : mesh.fh_range(f)) {
        auto t = mesh.texcoord2D(h);
        w.f64(t[0]); w.f64(t[1]);
      }
  w.u64(scalar_props.size());
  for (auto& [name, h] : scalar_props) {
    w.str(name);
    for (auto v : mesh.vertices()) w.f64(mesh.property(h, v));
  }
  w.u64(vector_props.size());
  for (auto& [name, h] : vector_props) {
    w.str(name);
    for (auto v : mesh.vertices()) {
      auto p = mesh.property(h, v);
      w.f64(p[0]); w.f64(p[1]); w.f64(p[2]);
    }
  }
}

void Mesh::hash(Hasher& h) const {
  // The serialized form is canonical (vertex order, face order, sorted property names).
  BinaryWriter w;
  serialize(w);
  h.add(w.data());
}

size_t Mesh::byte_size() const {
  size_t n = sizeof(*this) + mesh.n_vertices() * (3 * sizeof(double) + 64) +
             mesh.n_faces() * 16 + mesh.n_halfedges() * (16 + 2 * sizeof(double));
  n += mesh.n_vertices() * (scalar_props.size() * sizeof(double) + vector_props.size() * 3 * sizeof(double));
  return n;
}

std::string Mesh::summary() const {
  return fmt::format("mesh {} vertices, {} faces{}", mesh.n_vertices(), mesh.n_faces(), has_uvs() ? ", uv" : "");
}

std::vector<std::filesystem::path> Mesh::export_to(const std::filesystem::path& p) const {
  const auto file = with_default_extension(p, ".obj");
  const auto ext = file.extension().string();
  if (ext != ".obj" && ext != ".ply") throw std::runtime_error(fmt::format("a mesh exports as .obj or .ply, not '{}'", ext));
  // PLY carries the per-vertex properties too; a vector property becomes
  // name_x, name_y, name_z (mesh.load puts such triplets back together).
  VertexScalars scalars;
  for (const auto& [name, h] : scalar_props) {
    auto& out = scalars[name];
    for (auto v : mesh.vertices()) out.push_back(mesh.property(h, v));
  }
  for (const auto& [name, h] : vector_props)
    for (int k = 0; k < 3; ++k) {
      auto& out = scalars[name + "_" + "xyz"[k]];
      for (auto v : mesh.vertices()) out.push_back(mesh.property(h, v)[k]);
    }
  write_mesh(file, mesh, scalars);
  return {file};
}

static ValuePtr deserialize_mesh(BinaryReader& r, uint32_t) {
  auto m = std::make_shared<Mesh>();
  uint64_t nv = r.u64();
  if (nv > r.remaining() / 24) throw CorruptData("mesh vertex count past end of data");
  for (uint64_t i = 0; i < nv; ++i) {
    double x = r.f64(), y = r.f64(), z = r.f64();
    m->mesh.add_vertex(TriMesh::Point(x, y, z));
  }
  uint64_t nf = r.u64();
  if (nf > r.remaining() / 12) throw CorruptData("mesh face count past end of data");
  std::vector<TriMesh::VertexHandle> fv(3);
  for (uint64_t i = 0; i < nf; ++i) {
    for (int k = 0; k < 3; ++k) {
      uint32_t idx = r.u32();
      if (idx >= nv) throw CorruptData("mesh face index out of range");
      fv[k] = TriMesh::VertexHandle(int(idx));
    }
    if (!m->mesh.add_face(fv).is_valid()) throw CorruptData("mesh face could not be added (non-manifold)");
  }
  if (m->mesh.n_faces() != nf) throw CorruptData("mesh face count mismatch");
  if (r.u8()) {
    m->mesh.request_halfedge_texcoords2D();
    for (auto f : m->mesh.faces())
      for (auto h : m->mesh.fh_range(f)) {
        double u = r.f64(), v = r.f64();
        m->mesh.set_texcoord2D(h, TriMesh::TexCoord2D(u, v));
      }
  }
  uint64_t ns = r.u64();
  for (uint64_t k = 0; k < ns; ++k) {
    auto h = m->add_scalar_property(r.str());
    for (auto v : m->mesh.vertices()) m->mesh.property(h, v) = r.f64();
  }
  uint64_t nvec = r.u64();
  for (uint64_t k = 0; k < nvec; ++k) {
    auto h = m->add_vector_property(r.str());
    for (auto v : m->mesh.vertices()) {
      double x = r.f64(), y = r.f64(), z = r.f64();
      m->mesh.property(h, v) = OpenMesh::Vec3d(x, y, z);
    }
  }
  return m;
}

static ValueTypeInfo mesh_info() {
  return {Mesh::kType, 1, "a triangle mesh (OpenMesh) with per-corner UVs and named per-vertex properties", deserialize_mesh};
}
FURROW_VALUE_TYPE(mesh_info);

}  // namespace furrow
