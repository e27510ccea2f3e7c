// mesh.load: an OBJ or PLY file as a mesh value (export one with an output's
// `file: name.ply` or `.obj`).
#include <fmt/format.h>

#include "graph/registry.h"
#include "nodes/values/mesh.h"
#include "graph/types/metrics.h"
#include "nodes/mesh_io/mesh_file.h"

namespace furrow {

namespace {

// Puts PLY vertex scalars back on the mesh value: name_x/name_y/name_z
// triplets (how Mesh exports vector properties) as one vector property, the
// rest as scalar properties.
void attach_properties(Mesh& m, VertexScalars scalars) {
  for (auto it = scalars.begin(); it != scalars.end();) {
    const std::string& n = it->first;
    if (n.size() > 2 && n.compare(n.size() - 2, 2, "_x") == 0) {
      const std::string base = n.substr(0, n.size() - 2);
      auto y = scalars.find(base + "_y"), z = scalars.find(base + "_z");
      if (y != scalars.end() && z != scalars.end()) {
        auto h = m.add_vector_property(base);
        for (auto v : m.mesh.vertices()) {
          const size_t i = size_t(v.idx());
          m.mesh.property(h, v) = OpenMesh::Vec3d(it->second[i], y->second[i], z->second[i]);
        }
        scalars.erase(y);
        scalars.erase(z);
        it = scalars.erase(it);
        continue;
      }
    }
    ++it;
  }
  for (const auto& [name, values] : scalars) {
    auto h = m.add_scalar_property(name);
    for (auto v : m.mesh.vertices()) m.mesh.property(h, v) = values[size_t(v.idx())];
  }
}

}  // namespace

class MeshLoadNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("mesh.load", "1",
                    "An OBJ or PLY mesh file (ascii or binary PLY) as a triangle mesh: per-corner UVs and seams kept, "
                    "polygons triangulated, degenerate and non-manifold faces dropped and counted, PLY vertex properties "
                    "kept by name.")
        .output("mesh", "mesh", "the mesh")
        .output("metrics", "metrics", "mesh_vertices, mesh_triangles, mesh_dropped_degenerate, mesh_dropped_non_manifold")
        .param_path("file", std::nullopt, "the .obj or .ply file")
        .param_int("keep_vertices", 0, "keep only the first N vertices (0: all); faces using others are dropped", 0, 1e9)
        .param_bool("strict", false, "a non-manifold face is an error rather than dropped");
  }
  void compute(ComputeContext& ctx) const override {
    MeshReadOptions o;
    o.keep_vertices = size_t(ctx.params().get_int("keep_vertices"));
    o.strict_manifold = ctx.params().get_bool("strict");
    MeshReadReport rep;
    VertexScalars scalars;
    auto m = std::make_shared<Mesh>();
    m->mesh = read_mesh(ctx.params().get_string("file"), o, &rep, &scalars);
    attach_properties(*m, std::move(scalars));
    if (rep.dropped_degenerate || rep.dropped_non_manifold)
      ctx.log().warn(fmt::format("dropped {} degenerate and {} non-manifold triangles", rep.dropped_degenerate,
                                 rep.dropped_non_manifold));
    ctx.log().info(m->summary());
    auto metrics = std::make_shared<Metrics>();
    metrics->set("mesh_vertices", double(rep.vertices));
    metrics->set("mesh_triangles", double(rep.triangles));
    metrics->set("mesh_dropped_degenerate", double(rep.dropped_degenerate));
    metrics->set("mesh_dropped_non_manifold", double(rep.dropped_non_manifold));
    ctx.out("mesh", std::move(m));
    ctx.out("metrics", std::move(metrics));
  }
};
FURROW_NODE(MeshLoadNode);

}  // namespace furrow
