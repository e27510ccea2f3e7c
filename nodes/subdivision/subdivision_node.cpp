// mesh.subdivide: adaptive Loop subdivision of a mesh, or of every frame of
// an animation with one decision (the union over frames), so all frames get
// the same topology. Positions follow Loop's rules; per-vertex properties
// and per-corner UVs interpolate linearly.
#include <fmt/format.h>

#include "graph/registry.h"
#include "graph/types/metrics.h"
#include "graph/types/mesh.h"
#include "graph/types/sequence.h"
#include "nodes/mesh_io/mesh_arrays.h"
#include "nodes/subdivision/adaptive_loop.h"

namespace furrow {

namespace {

std::shared_ptr<Mesh> refined(const Mesh& in, const SubdivisionPlan& plan, const std::string& where) {
  auto out = std::make_shared<Mesh>();
  try {
    out->mesh = mesh_from_arrays(plan.F, plan.loop * positions_of(in.mesh), plan.corner_uv);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: refined {}", where, e.what()));
  }
  TriMesh& m = out->mesh;
  for (const auto& [name, h] : in.scalar_props) {
    Eigen::VectorXd d(Eigen::Index(in.mesh.n_vertices()));
    for (auto v : in.mesh.vertices()) d[v.idx()] = in.mesh.property(h, v);
    const Eigen::VectorXd r = plan.linear * d;
    auto oh = out->add_scalar_property(name);
    for (auto v : m.vertices()) m.property(oh, v) = r[v.idx()];
  }
  for (const auto& [name, h] : in.vector_props) {
    Eigen::MatrixXd d(Eigen::Index(in.mesh.n_vertices()), 3);
    for (auto v : in.mesh.vertices())
      for (int c = 0; c < 3; ++c) d(v.idx(), c) = in.mesh.property(h, v)[c];
    const Eigen::MatrixXd r = plan.linear * d;
    auto oh = out->add_vector_property(name);
    for (auto v : m.vertices()) m.property(oh, v) = OpenMesh::Vec3d(r(v.idx(), 0), r(v.idx(), 1), r(v.idx(), 2));
  }
  return out;
}

}  // namespace

class SubdivideNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("mesh.subdivide", "1",
                    "Adaptive Loop subdivision (paper 6.3, Fig. 7): triangles whose wrinkle displacement (a scalar "
                    "property) exceeds epsilon at all three vertices (rule all, the paper's) or at any (rule max) are "
                    "split, level by level, with red-green closure so the mesh stays conforming. Given frames, the "
                    "decision is the union over all of them and every frame gets the same topology. Positions follow "
                    "Loop's rules where refined (nothing moves elsewhere); properties and per-corner UVs interpolate.")
        .input("mesh", "mesh", "one mesh (or connect frames)", true)
        .input("frames", "seq<mesh>", "an animation: meshes of one topology", true)
        .output("mesh", "mesh", "the refined mesh (the first frame's, given frames)")
        .output("frames", "seq<mesh>", "every frame refined with the same topology (one item for a single mesh)")
        .output("metrics", "metrics", "input_faces, subdivided_faces, refined_faces, flagged_faces, vertices")
        .param_string("property", "displacement", "the per-vertex scalar deciding the refinement")
        .param_float("epsilon", 0.01, "threshold on |property| (model units)", 0, 1e9)
        .param_string("rule", "all", "all: every vertex of the triangle above epsilon (the paper); max: any")
        .param_int("levels", 1, "refinement levels", 0, 8);
  }
  void compute(ComputeContext& ctx) const override {
    std::vector<std::shared_ptr<const Mesh>> frames;
    if (ctx.has_input("frames")) {
      auto seq = ctx.in<Sequence>("frames");
      for (size_t i = 0; i < seq->size(); ++i) frames.push_back(seq->item<Mesh>(i));
    } else if (ctx.has_input("mesh")) {
      frames.push_back(ctx.in<Mesh>("mesh"));
    } else {
      throw std::runtime_error("mesh.subdivide: connect 'mesh' or 'frames'");
    }
    if (frames.empty()) throw std::runtime_error("mesh.subdivide: 'frames' is empty");
    const std::string prop = ctx.params().get_string("property");
    const TriMesh& first = frames[0]->mesh;
    const Eigen::MatrixX3i F = triangles_of(first);
    Eigen::MatrixXd d(Eigen::Index(first.n_vertices()), Eigen::Index(frames.size()));
    for (size_t t = 0; t < frames.size(); ++t) {
      const Mesh& f = *frames[t];
      if (f.mesh.n_vertices() != first.n_vertices() || f.mesh.n_faces() != first.n_faces() || triangles_of(f.mesh) != F)
        throw std::runtime_error(fmt::format("mesh.subdivide: frame {} has another topology than frame 0", t));
      auto it = f.scalar_props.find(prop);
      if (it == f.scalar_props.end()) throw std::runtime_error(fmt::format("mesh.subdivide: frame {} has no scalar property '{}'", t, prop));
      for (auto v : f.mesh.vertices()) d(v.idx(), Eigen::Index(t)) = f.mesh.property(it->second, v);
    }
    AdaptiveLoopOptions o;
    o.epsilon = ctx.params().get_float("epsilon");
    o.rule = ctx.params().get_string("rule");
    o.levels = int(ctx.params().get_int("levels"));
    const SubdivisionPlan plan = plan_adaptive_loop(F, corner_uvs_of(first), d, o);
    std::vector<ValuePtr> items;
    for (size_t t = 0; t < frames.size(); ++t) items.push_back(refined(*frames[t], plan, fmt::format("mesh.subdivide: frame {}", t)));
    auto metrics = std::make_shared<Metrics>();
    metrics->set("input_faces", double(F.rows()));
    metrics->set("subdivided_faces", double(plan.F.rows()));
    int refined_count = 0, flagged = 0;
    for (int r : plan.refined_per_level) refined_count += r;
    for (int r : plan.flagged_per_level) flagged += r;
    metrics->set("refined_faces", refined_count);
    metrics->set("flagged_faces", flagged);
    metrics->set("vertices", plan.vertices());
    ctx.out("mesh", items[0]);
    ctx.out("frames", std::make_shared<Sequence>("mesh", std::move(items)));
    ctx.out("metrics", std::move(metrics));
  }
};
FURROW_NODE(SubdivideNode);

}  // namespace furrow
