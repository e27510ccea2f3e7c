// mesh.load: an OBJ, PLY or glTF file as a mesh value (export one with an
// output's `file: name.ply` or `.obj`).
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/values/mesh.h"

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

// What the hygiene did, as warnings a user reads and metrics a graph keeps.
void report_hygiene(const MeshReadReport& rep, const std::string& file, Logger& log, Metrics& m) {
  for (const std::string& w : rep.warnings) log.warn(w);
  if (rep.dropped_degenerate || rep.dropped_non_manifold)
    log.warn(fmt::format("{}: dropped {} degenerate and {} non-manifold triangles", file, rep.dropped_degenerate,
                         rep.dropped_non_manifold));
  if (rep.reoriented)
    log.warn(fmt::format("{}: {} of {} triangles were wound against their neighbours or inward; rewound outward", file,
                         rep.reoriented, rep.triangles));
  if (rep.non_orientable)
    log.warn(fmt::format("{}: {} of {} pieces cannot be wound consistently (a fold such as a Möbius strip)", file,
                         rep.non_orientable, rep.components));
  if (rep.dropped_unreferenced)
    log.warn(fmt::format("{}: dropped {} vertices no triangle uses (landmark indices still refer to the file's "
                         "vertices: connect source_vertex to face.from_mesh)", file, rep.dropped_unreferenced));
  m.set("mesh_vertices", double(rep.vertices));
  m.set("mesh_triangles", double(rep.triangles));
  m.set("mesh_dropped_degenerate", double(rep.dropped_degenerate));
  m.set("mesh_dropped_non_manifold", double(rep.dropped_non_manifold));
  m.set("mesh_dropped_unreferenced", double(rep.dropped_unreferenced));
  m.set("mesh_reoriented", double(rep.reoriented));
  m.set("mesh_components", double(rep.components));
  m.set("mesh_non_orientable", double(rep.non_orientable));
  m.set("mesh_boundary_loops", double(rep.boundary_loops));
}

namespace {

struct MeshLoadOptions {
  std::string file = std::string();
  int64_t keep_vertices = 0;
  bool strict = false;
  bool orient = true;
  bool drop_unreferenced = true;
};

const ParamBinding<MeshLoadOptions>& mesh_load_params() {
  static const auto b = ParamBinding<MeshLoadOptions>()
                            .required_path("file", &MeshLoadOptions::file, "the .obj, .ply, .glb or .gltf file")
                            .add("keep_vertices", &MeshLoadOptions::keep_vertices,
                                 "keep only the first N vertices (0: all); faces using others are dropped", 0, 1e9)
                            .add("strict", &MeshLoadOptions::strict, "a non-manifold face is an error rather than dropped")
                            .add("orient", &MeshLoadOptions::orient, "wind every triangle consistently with its neighbours, and outward")
                            .add("drop_unreferenced", &MeshLoadOptions::drop_unreferenced,
                                 "drop vertices no triangle uses (a stray vertex has nothing to deform with)");
  return b;
}

}  // namespace

class MeshLoadNode final : public Node {
  static constexpr Out<Mesh> kMesh{"mesh"};
  static constexpr Out<Metrics> kMetrics{"metrics"};
  static constexpr Out<Vector> kSourceVertex{"source_vertex"};

 public:
  static NodeSpec describe() {
    return mesh_load_params().declare(
        NodeSpec("mesh.load", "2",
                 "An OBJ, PLY (ascii or binary) or glTF 2.0 (.glb, .gltf) mesh file as a triangle mesh: per-corner UVs "
                 "and seams kept, polygons triangulated, degenerate and non-manifold faces dropped and counted, PLY "
                 "vertex properties kept by name. A glTF scene: every triangle primitive placed by its node, welded "
                 "at UV seams, its morph targets as vector properties morph_NAME (meshopt-compressed, quantized "
                 "and sparse data read; skins ignored). For meshes from elsewhere (on by default): windings made consistent and outward, "
                 "vertices no triangle uses dropped (source_vertex maps the rest to the file's indices), holes counted.")
            .output(kMesh, "the mesh")
            .output(kMetrics,
                    "mesh_vertices, mesh_triangles, mesh_dropped_degenerate, mesh_dropped_non_manifold, "
                    "mesh_dropped_unreferenced, mesh_reoriented, mesh_components, mesh_non_orientable, mesh_boundary_loops")
            .output(kSourceVertex, "each vertex's index in the file (for landmark lists written against the file)"));
  }
  void compute(ComputeContext& ctx) const override {
    const MeshLoadOptions opts = mesh_load_params().read(ctx.params());
    MeshReadOptions o;
    o.keep_vertices = size_t(opts.keep_vertices);
    o.strict_manifold = opts.strict;
    o.orient = opts.orient;
    o.drop_unreferenced = opts.drop_unreferenced;
    MeshReadReport rep;
    VertexScalars scalars;
    auto m = std::make_shared<Mesh>();
    const std::string file = opts.file;
    m->mesh = read_mesh(file, o, &rep, &scalars);
    attach_properties(*m, std::move(scalars));
    auto metrics = std::make_shared<Metrics>();
    report_hygiene(rep, file, ctx.log(), *metrics);
    ctx.log().info(m->summary());
    Eigen::VectorXd source(Eigen::Index(m->mesh.n_vertices()));
    for (Eigen::Index v = 0; v < source.size(); ++v)
      source[v] = rep.source_vertex.empty() ? double(v) : double(rep.source_vertex[size_t(v)]);
    ctx.out(kMesh, std::move(m));
    ctx.out(kMetrics, std::move(metrics));
    ctx.out(kSourceVertex, std::make_shared<Vector>(std::move(source)));
  }
};
FURROW_NODE(MeshLoadNode);

}  // namespace furrow
