// mesh.subdivide: adaptive Loop subdivision of a mesh and/or every frame of
// an animation with one decision (the union over frames, possibly of other
// meshes: a first transfer's wrinkles), so all of them get the same topology. Positions follow Loop's rules; per-vertex properties
// and per-corner UVs interpolate linearly.
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/sequence.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/subdivision/adaptive_loop.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

std::shared_ptr<Mesh> refined(const Mesh& in, const SubdivisionPlan& plan, const std::string& where) {
  try {
    return std::make_shared<Mesh>(remeshed(in, plan.F, plan.loop * positions_of(in.mesh), plan.corner_uv, plan.linear));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: refined {}", where, e.what()));
  }
}

// The property that decides, before the subdivision's own options.
struct DecidingProperty {
  std::string property = "displacement";
};

const ParamBinding<DecidingProperty>& deciding_property_params() {
  static const auto b =
      ParamBinding<DecidingProperty>().add("property", &DecidingProperty::property, "the per-vertex scalar deciding the refinement");
  return b;
}

const ParamBinding<AdaptiveLoopOptions>& subdivision_params() {
  static const auto binding = ParamBinding<AdaptiveLoopOptions>()
      .add("epsilon", &AdaptiveLoopOptions::epsilon, "threshold on |property| (model units; cm for Furrow's faces)", 0, 1e9)
      .choice("rule", &AdaptiveLoopOptions::rule, {"max", "all"},
              "max: any vertex of the triangle above epsilon (the paper's formula); all: every vertex (its wording)")
      .add("levels", &AdaptiveLoopOptions::levels, "refinement levels", 0, 8);
  return binding;
}

}  // namespace

class SubdivideNode final : public Node {
  static constexpr OptionalIn<Mesh> kMesh{"mesh"};
  static constexpr OptionalIn<Seq<Mesh>> kFrames{"frames"};
  static constexpr OptionalIn<Scalar> kUnitsScale{"units_scale"};
  static constexpr OptionalIn<Seq<Mesh>> kDecideBy{"decide_by"};
  static constexpr Out<Mesh> kMeshOut{"mesh"};
  static constexpr Out<Seq<Mesh>> kFramesOut{"frames"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return subdivision_params().declare(deciding_property_params().declare(
        NodeSpec("mesh.subdivide", "3",
                 "Adaptive Loop subdivision (paper 6.3, Fig. 7): triangles whose wrinkle displacement (a scalar "
                 "property) exceeds epsilon at any vertex (rule max, the paper's formula) or at all three (rule all, its wording) are "
                 "split, level by level, with red-green closure so the mesh stays conforming. The decision is the "
                 "union over all frames (of decide_by, else of the inputs), so the mesh and every frame get the "
                 "same topology. Positions follow Loop's rules where refined (nothing moves elsewhere); "
                 "properties and per-corner UVs interpolate.")
            .input(kMesh, "a mesh to refine (e.g. a target's neutral)")
            .input(kFrames, "an animation to refine: meshes of the mesh's topology")
            .input(kUnitsScale,
                   "the mesh's units per unit of epsilon (mesh.register's units_scale: epsilon stays in the reference's "
                   "units for a target in mm or m); default 1")
            .input(kDecideBy, "meshes of that topology carrying the property (e.g. a first transfer's frames); default: the inputs")
            .output(kMeshOut, "the refined mesh (the first refined frame when no mesh is given)")
            .output(kFramesOut, "every frame refined with the same topology (the mesh alone when no frames are given)")
            .output(kMetrics, "input_faces, subdivided_faces, refined_faces, flagged_faces, vertices")));
  }
  // Frames are read one at a time, twice (the decision over all of them, then
  // each refined and appended): a long animation is never held.
  void compute(ComputeContext& ctx) const override {
    std::shared_ptr<const Mesh> single;
    std::shared_ptr<const Sequence> frames, deciders;
    if (ctx.has(kMesh)) single = ctx.in(kMesh);
    if (ctx.has(kFrames)) {
      frames = ctx.in(kFrames);
      if (frames->size() == 0) throw std::runtime_error("input 'frames' is empty");
    }
    if (!single && !frames) throw std::runtime_error("connect 'mesh' or 'frames'");
    if (ctx.has(kDecideBy)) {
      deciders = ctx.in(kDecideBy);
      if (deciders->size() == 0) throw std::runtime_error("input 'decide_by' is empty");
    }
    const std::shared_ptr<const Mesh> frame0 = frames ? frames->item<Mesh>(0) : nullptr;
    const TriMesh& first = single ? single->mesh : frame0->mesh;
    const Eigen::MatrixX3i F = triangles_of(first);
    auto same_topology = [&](const Mesh& m, const std::string& what) {
      if (m.mesh.n_vertices() != first.n_vertices() || m.mesh.n_faces() != first.n_faces() || triangles_of(m.mesh) != F)
        throw std::runtime_error(fmt::format("{} has another topology ({} vertices, {} faces) than {} ({} vertices, {} faces)",
                                             what, m.mesh.n_vertices(), m.mesh.n_faces(), single ? "'mesh'" : "frame 0",
                                             first.n_vertices(), first.n_faces()));
    };
    const std::string prop = deciding_property_params().read(ctx.params()).property;
    // The deciding meshes: decide_by's, else the mesh and the frames.
    const size_t n_frames = frames ? frames->size() : 0;
    const size_t n_deciders = deciders ? deciders->size() : size_t(single ? 1 : 0) + n_frames;
    Eigen::MatrixXd d(Eigen::Index(first.n_vertices()), Eigen::Index(n_deciders));
    for (size_t t = 0; t < n_deciders; ++t) {
      ctx.check_cancelled();
      std::shared_ptr<const Mesh> f;
      std::string what;
      if (deciders) f = deciders->item<Mesh>(t), what = fmt::format("deciding mesh {}", t);
      else if (single && t == 0) f = single, what = "'mesh'";
      else {
        const size_t i = t - (single ? 1 : 0);
        f = frames->item<Mesh>(i), what = fmt::format("'frames' item {}", i);
      }
      same_topology(*f, what);
      try {
        d.col(Eigen::Index(t)) = scalar_property(*f, prop);
      } catch (const std::runtime_error& e) {
        throw std::runtime_error(fmt::format("deciding mesh {}: {}", t, e.what()));
      }
      ctx.progress().update(double(t + 1), double(n_deciders + n_frames), "deciding");
    }
    AdaptiveLoopOptions options = subdivision_params().read(ctx.params());
    if (ctx.has(kUnitsScale)) {
      const double s = ctx.in(kUnitsScale)->value;
      if (!(s > 0)) throw std::invalid_argument(fmt::format("input 'units_scale' is {}; it must be positive", s));
      options.epsilon *= s;
    }
    const SubdivisionPlan plan = plan_adaptive_loop(F, corner_uvs_of(first), d, options);
    ValuePtr mesh_out;
    for (size_t t = 0; t < n_frames; ++t) {
      ctx.check_cancelled();
      const auto f = frames->item<Mesh>(t);
      if (deciders) same_topology(*f, fmt::format("'frames' item {}", t));  // checked while deciding otherwise
      ValuePtr r = refined(*f, plan, fmt::format("frame {}", t));
      if (t == 0 && !single) mesh_out = r;
      ctx.append_frame(kFramesOut, std::move(r), frames->time_of(t));
      ctx.progress().update(double(n_deciders + t + 1), double(n_deciders + n_frames), "refining");
    }
    if (single) mesh_out = refined(*single, plan, "mesh");
    if (n_frames == 0) ctx.append_frame(kFramesOut, mesh_out);
    auto metrics = std::make_shared<Metrics>();
    metrics->set("input_faces", double(F.rows()));
    metrics->set("subdivided_faces", double(plan.F.rows()));
    int refined_count = 0, flagged = 0;
    for (int r : plan.refined_per_level) refined_count += r;
    for (int r : plan.flagged_per_level) flagged += r;
    metrics->set("refined_faces", refined_count);
    metrics->set("flagged_faces", flagged);
    metrics->set("vertices", plan.vertices());
    ctx.out(kMeshOut, std::move(mesh_out));
    ctx.out(kMetrics, std::move(metrics));
  }
};
FURROW_NODE(SubdivideNode);

}  // namespace furrow
