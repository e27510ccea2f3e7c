// mesh.region_gain_check: whether a per-region wrinkle gain (map.region_gain,
// the graphs' wrinkle_gain) did what it says, frame by frame, on the meshes
// it reached: the reference's, or a target's of another topology after
// transfer, each measured in its own face regions (placed from its model's
// landmarks). region_gain_check.h defines the measures.
#include <fmt/format.h>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/face_model_value.h"
#include "nodes/stages/face_model/region_gain_check.h"
#include "nodes/adapters/shared/region_gains_param.h"
#include "nodes/values/mesh_properties.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct PropertyOption {
  std::string property = "displacement";
};

const ParamBinding<PropertyOption>& property_params() {
  static const auto b = ParamBinding<PropertyOption>().add("property", &PropertyOption::property,
                                                           "the per-vertex wrinkle displacement (transfer.wrinkles': wrinkle)");
  return b;
}

}  // namespace

class MeshRegionGainCheckNode final : public Node {
  static constexpr In<Seq<Mesh>> kBefore{"before"};
  static constexpr In<Seq<Mesh>> kAfter{"after"};
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr OptionalIn<Mesh> kNeutral{"neutral"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("mesh.region_gain_check", "1",
                    "Measures per-region wrinkle gains on meshes with and without them, frame by frame: in each "
                    "gained region's core (weight 1, no other gained region's border band there) the RMS after over "
                    "the RMS before against the gain (error |ratio/gain − 1|, for gain 0 the ratio), and outside "
                    "every gained region and its band the RMS of the change over the cores' RMS (leakage). The "
                    "regions are placed on the model's neutral face from its 68 landmarks, so the meshes must have "
                    "the model's topology, or the neutral input's (a target's subdivision).");
    spec.input(kBefore, "the meshes without the gains, each with the property")
        .input(kAfter, "the same frames with the gains")
        .input(kModel, "the meshes' face model: its neutral and 68 landmarks place the regions")
        .input(kNeutral,
               "the meshes' neutral when it is not the model's: a subdivision of it (its vertices keep their "
               "indices, so the model's landmarks still index it)")
        .output(kMetrics,
                "gain_error, leakage (the largest over frames), and per frame gain_error_NNN, leakage_NNN, "
                "ratio_<region>_NNN");
    return gains_params("the gains applied").declare(property_params().declare(spec));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort&) const override {
    if (!any_region_gain(region_gains_param(p))) throw std::invalid_argument("param 'gains': no gain other than 1, so nothing to check");
  }
  void compute(ComputeContext& ctx) const override {
    auto before = ctx.in(kBefore);
    auto after = ctx.in(kAfter);
    const FaceModel& fm = ctx.in(kModel)->model;
    if (before->size() == 0) throw std::runtime_error("input 'before' is empty");
    if (before->size() != after->size())
      throw std::runtime_error(fmt::format("input 'before' has {} frames, 'after' {}", before->size(), after->size()));
    const auto gains = region_gains_param(ctx.params());
    const std::string prop = property_params().read(ctx.params()).property;
    FaceRegions regions;
    try {
      regions = face_regions(positions_of(ctx.has(kNeutral) ? ctx.in(kNeutral)->mesh : fm.neutral), fm.landmarks);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("input 'model': {}", e.what()));
    }
    auto m = std::make_shared<Metrics>();
    double worst_error = 0, worst_leak = 0;
    for (size_t i = 0; i < before->size(); ++i) {
      const Eigen::VectorXd b = frame_scalar_property(*before, i, prop, "before");
      const Eigen::VectorXd a = frame_scalar_property(*after, i, prop, "after");
      RegionGainCheck c;
      try {
        c = check_region_gain(regions, gains, b, a);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(fmt::format("frame {}: {}", i, e.what()));
      }
      m->set(fmt::format("gain_error_{:03d}", i), c.gain_error);
      m->set(fmt::format("leakage_{:03d}", i), c.leakage);
      for (const RegionScaling& r : c.regions) m->set(fmt::format("ratio_{}_{:03d}", r.region, i), r.ratio);
      worst_error = std::max(worst_error, c.gain_error);
      worst_leak = std::max(worst_leak, c.leakage);
    }
    m->set("gain_error", worst_error);
    m->set("leakage", worst_leak);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(MeshRegionGainCheckNode);

}  // namespace furrow
