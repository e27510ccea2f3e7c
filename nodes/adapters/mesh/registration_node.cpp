// mesh.register: non-rigid registration of a source mesh onto a target
// surface of any topology (paper 6.1), markers from lists or from the face
// models' landmarks.
#include <fmt/format.h>

#include <cmath>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/face_model_value.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/adapters/shared/marker_params.h"
#include "nodes/stages/registration/nonrigid_icp.h"
#include "nodes/adapters/shared/registration_metrics.h"
#include "base/geometry/unit_ratio.h"

namespace furrow {

namespace {
const ParamBinding<NonRigidIcpOptions>& registration_params() {
  using O = NonRigidIcpOptions;
  static const auto binding = ParamBinding<O>()
      .add("stiffness", &O::stiffness, "stiffness schedule, stiff to flexible")
      .add("iterations", &O::iterations_per_stage, "closest-point updates per stiffness", 1, 100)
      .add("marker_weight", &O::marker_weight, "weight of the markers against one closest point", 0, 1e9)
      .add("max_normal_angle", &O::max_normal_angle, "degrees; matches whose normals disagree more are rejected", 0, 180)
      .add("max_distance", &O::max_distance, "fraction of the target's size beyond which a match is rejected", 0, 1e9);
  return binding;
}
std::vector<std::string> units_choices() {
  std::vector<std::string> out = {"auto"};
  for (const auto& u : unit_names()) out.push_back(u);
  return out;
}

// mesh.register's markers and units, before the registration's own options.
struct MarkerUnitParams {
  std::vector<double> source_markers;
  std::vector<double> target_markers;
  std::string source_units = "auto";
  std::string target_units = "auto";
};

const ParamBinding<MarkerUnitParams>& marker_unit_params() {
  using P = MarkerUnitParams;
  static const auto b = ParamBinding<P>()
                            .add("source_markers", &P::source_markers, "source vertex indices of the markers")
                            .add("target_markers", &P::target_markers, "target vertex indices, one per source marker")
                            .choice("source_units", &P::source_units, units_choices(), "the source's unit, if known (auto: not stated)")
                            .choice("target_units", &P::target_units, units_choices(),
                                    "the target's unit, if known: with both stated, units_scale is their ratio, and a registration "
                                    "whose sizes say otherwise (a face in mm said to be in cm) is an error naming what they show; "
                                    "auto: units_scale from the sizes alone");
  return b;
}

// Stated units win where both are given and the sizes agree; else the sizes'.
double units_scale(const MarkerUnitParams& p, double measured, Metrics& m) {
  const std::string& source = p.source_units;
  const std::string& target = p.target_units;
  if (source == "auto" || target == "auto") return unit_ratio(measured).ratio;
  if (const std::string why = stated_units_disagree(source, target, measured); !why.empty())
    throw std::invalid_argument(why + " (state the units it is in, or leave them auto)");
  const double stated = stated_unit_ratio(source, target);
  m.set("registration_unit_ratio", stated);
  return stated;
}

}  // namespace

class RegisterNode final : public Node {
  static constexpr In<Mesh> kSource{"source"};
  static constexpr In<Mesh> kTarget{"target"};
  static constexpr OptionalIn<FaceModelValue> kSourceModel{"source_model"};
  static constexpr OptionalIn<FaceModelValue> kTargetModel{"target_model"};
  static constexpr Out<Mesh> kRegistered{"registered"};
  static constexpr Out<Scalar> kUnitsScale{"units_scale"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return registration_params().declare(marker_unit_params().declare(
        NodeSpec("mesh.register", "3",
                 "Non-rigid registration (optimal-step NICP, Amberg et al.) of the source onto the target surface: "
                 "the source's topology and UVs on the target's shape. Markers: source_markers/target_markers, or "
                 "the landmarks of source_model/target_model (same convention, e.g. iBUG 68). Units are normalised "
                 "by a marker similarity first; source_units and target_units, when stated, are checked against it.")
            .input(kSource, "the mesh to deform (e.g. the reference neutral S_n)")
            .input(kTarget, "the surface to reach (e.g. T_n or T_e)")
            .input(kSourceModel, "landmarks of the source (when source_markers is empty)")
            .input(kTargetModel, "landmarks of the target (when target_markers is empty)")
            .output(kRegistered, "the source's topology on the target's surface")
            .output(kUnitsScale,
                    "target units per source unit when the faces' sizes show a change of units (10: the target in mm where "
                    "the source is in cm), else 1: for thresholds given in the source's units (mesh.subdivide)")
            .output(kMetrics,
                    "registration_marker_rms; registration_surface_rms and registration_surface_max (every source "
                    "vertex to its closest target point, floating ones included); registration_rejected_fraction "
                    "(vertices with no accepted match: beyond the target's border, too far, or normals disagreeing; a "
                    "warning above 10%); registration_accepted_rms (the surface RMS over accepted vertices only: what NICP "
                    "fits); registration_scale (the marker similarity's), registration_unit_ratio (units_scale)")));
  }
  void compute(ComputeContext& ctx) const override {
    auto source = ctx.in(kSource);
    auto target = ctx.in(kTarget);
    const Params& p = ctx.params();
    const MarkerUnitParams mu = marker_unit_params().read(p);
    const auto markers =
        marker_pairs(ctx, {"source_markers", mu.source_markers, kSourceModel}, {"target_markers", mu.target_markers, kTargetModel});
    NonRigidIcpOptions o = registration_params().read(p);
    const int total = int(o.stiffness.size()) * o.iterations_per_stage;
    o.progress = [&](int stage, int it, double rms) {
      ctx.check_cancelled();
      ctx.progress().update(stage * o.iterations_per_stage + it + 1, total, fmt::format("iterations, surface RMS {:.4g}", rms));
    };
    const Registration r = register_nonrigid(triangles_of(source->mesh), positions_of(source->mesh), triangles_of(target->mesh),
                                             positions_of(target->mesh), markers, o);
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_from_arrays(triangles_of(source->mesh), r.positions, corner_uvs_of(source->mesh));
    auto m = std::make_shared<Metrics>();
    report_registration(*m, ctx.log(), r.report);
    ctx.out(kRegistered, std::move(out));
    ctx.out(kUnitsScale, std::make_shared<Scalar>(units_scale(mu, r.report.scale, *m)));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(RegisterNode);

}  // namespace furrow
