// mesh.export_gltf: an animation of meshes (the wrinkled target, every frame
// one topology) as one GLB an engine or a DCC tool imports: the first frame
// as the mesh, each later frame a morph target, a clip that plays them at
// the frames' times (nodes/stages/mesh_io/gltf_writer.h).
#include <fmt/format.h>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/mesh_io/gltf_writer.h"
#include "nodes/values/gltf_file.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct ExportGltfOptions {
  bool meshopt = false;
  double fps = 30;
  std::string name = "furrow";
};

const ParamBinding<ExportGltfOptions>& export_gltf_params() {
  static const auto b = ParamBinding<ExportGltfOptions>()
                            .add("meshopt", &ExportGltfOptions::meshopt, "compress every buffer (EXT_meshopt_compression)")
                            .add("fps", &ExportGltfOptions::fps, "frame times where the frames have none", 1e-3, 1e6)
                            .add("name", &ExportGltfOptions::name, "the mesh's and node's name in the file");
  return b;
}

}  // namespace

class ExportGltfNode final : public Node {
  static constexpr In<Seq<Mesh>> kFrames{"frames"};
  static constexpr Out<GltfFile> kGlb{"glb"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return export_gltf_params().declare(
        NodeSpec("mesh.export_gltf", "1",
                 "Frames of one topology as a glTF 2.0 binary (GLB): the first frame is the mesh (positions, normals, "
                 "UVs), each later frame a morph target (its offset from the first, with its normals' change), and a "
                 "clip that shows frame k at its time, linear between (three.js's AnimationMixer, Blender, engines "
                 "play it). `meshopt` compresses it (EXT_meshopt_compression; three.js r122 and later, gltfpack, "
                 "Blender 3.x decode it).")
            .input(kFrames, "the animation, one topology (e.g. lib/wrinkle_target.yaml's whole)")
            .output(kGlb, "the file (exports as .glb)")
            .output(kMetrics, "gltf_frames, gltf_vertices, gltf_bytes"));
  }
  void compute(ComputeContext& ctx) const override {
    const ExportGltfOptions o = export_gltf_params().read(ctx.params());
    const auto frames = ctx.in(kFrames);
    if (frames->size() == 0) throw std::runtime_error("input 'frames' is empty: nothing to export");
    const auto first = frames->item<Mesh>(0);
    const Eigen::MatrixX3i F = triangles_of(first->mesh);
    std::vector<Eigen::MatrixX3d> positions;
    std::vector<double> times;
    for (size_t i = 0; i < frames->size(); ++i) {
      const auto m = frames->item<Mesh>(i);
      if (m->mesh.n_vertices() != first->mesh.n_vertices() || m->mesh.n_faces() != first->mesh.n_faces() || triangles_of(m->mesh) != F)
        throw std::runtime_error(fmt::format("frame {}: another topology than frame 0's ({} vertices, {} triangles against {}, {}): "
                                             "one GLB animates one mesh", i, m->mesh.n_vertices(), m->mesh.n_faces(),
                                             first->mesh.n_vertices(), first->mesh.n_faces()));
      positions.push_back(positions_of(m->mesh));
      times.push_back(frames->time_of(i).value_or(double(i) / o.fps));
    }
    for (size_t i = 1; i < times.size(); ++i)
      if (!(times[i] > times[i - 1])) throw std::runtime_error(fmt::format("frame {}: its time {} is not after frame {}'s ({})", i, times[i], i - 1, times[i - 1]));
    GltfMorphMesh mesh = morph_mesh_of_frames(F, positions, times, first->has_uvs() ? corner_uvs_of(first->mesh) : Eigen::MatrixXd());
    mesh.mesh_name = o.name;
    mesh.clip_name = mesh.mesh_name;
    auto out = std::make_shared<GltfFile>();
    out->glb = write_glb(mesh, {.meshopt = o.meshopt});
    out->frames = int(frames->size());
    out->vertices = long(first->mesh.n_vertices());
    auto metrics = std::make_shared<Metrics>();
    metrics->set("gltf_frames", double(out->frames));
    metrics->set("gltf_vertices", double(out->vertices));
    metrics->set("gltf_bytes", double(out->glb.size()));
    ctx.log().info(out->summary());
    ctx.out(kGlb, std::move(out));
    ctx.out(kMetrics, std::move(metrics));
  }
};
FURROW_NODE(ExportGltfNode);

}  // namespace furrow
