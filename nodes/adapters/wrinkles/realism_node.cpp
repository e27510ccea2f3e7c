// wrinkles.realism: how real a sequence of wrinkle fields looks, per named
// region, measured as captured detail is (wrinkle_realism.h), so the
// generator's truth and what a model learns can be held against real
// figures (docs/wrinkle-model.md).
#include <cmath>
#include <fmt/format.h>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/unit_ratio.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/wrinkles/wrinkle_realism.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

// wrinkles.realism's params: which property and how frames are named, around
// the measure's own options (its defaults).
struct WrinkleRealismOptions {
  std::string property = "displacement";
  std::vector<std::string> labels;
  RealismOptions measure;
};

const ParamBinding<WrinkleRealismOptions>& wrinkle_realism_params() {
  using O = WrinkleRealismOptions;
  using R = RealismOptions;
  static const auto b = ParamBinding<O>()
                            .add("property", &O::property, "the per-vertex displacement along the normal")
                            .add("labels", &O::labels, "one name per frame (default: 000, 001, ...)")
                            .add("texel_mm", &O::measure, &R::texel_mm, "grid spacing in mm", 0.05, 20)
                            .add("band_sigma_mm", &O::measure, &R::band_sigma_mm,
                                 "the band-pass: detail is what a Gaussian blur of this sigma removes", 0.5, 100)
                            .add("shift_mm", &O::measure, &R::shift_mm, "the regularity's shift along the lines, mm", 1, 100);
  return b;
}

}  // namespace

class WrinkleRealismNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr In<Seq<Mesh>> kMeshes{"meshes"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return wrinkle_realism_params().declare(
        NodeSpec("wrinkles.realism", "1",
                 "How real wrinkles look, measured as captured detail is: each frame's per-vertex displacement on a "
                 "frontal grid of the model's mean face at about 1 mm per texel, band-passed (minus its Gaussian "
                 "blur), then per named region (forehead, glabella, crows_feet_L/R, under_eye_L/R, nasolabial_L/R, "
                 "cheek_L/R, chin) the RMS depth in mm, and on the forehead the lines' spacing (mm) and regularity "
                 "(correlation with itself shifted along the lines; real foreheads 0.29 +- 0.17).")
            .input(kModel, "the face model: its mean face, landmarks and units place the regions")
            .input(kMeshes, "frames on the model's topology, each with the property")
            .output(kMetrics,
                    "LABEL_REGION_rms_mm, LABEL_face_rms_mm, LABEL_forehead_spacing_mm and LABEL_forehead_regularity "
                    "(the last two only where the forehead has lines)"));
  }
  void compute(ComputeContext& ctx) const override {
    const WrinkleRealismOptions opts = wrinkle_realism_params().read(ctx.params());
    auto model = ctx.in(kModel);
    auto frames = ctx.in(kMeshes);
    const FaceModel& fm = model->model;
    const auto labels = opts.labels;
    if (!labels.empty() && labels.size() != frames->size())
      throw std::runtime_error(fmt::format("param 'labels' names {} frames, input 'meshes' has {}", labels.size(), frames->size()));
    const RealismOptions& o = opts.measure;
    double mm_per_unit = 0;
    try {
      mm_per_unit = stated_unit_ratio(fm.units, "mm");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("input 'model': {}", e.what()));
    }
    const Eigen::MatrixX3i F = triangles_of(fm.neutral);
    const Eigen::MatrixX3d rest = positions_of(fm.neutral);
    auto m = std::make_shared<Metrics>();
    for (size_t i = 0; i < frames->size(); ++i) {
      const std::string label = labels.empty() ? fmt::format("{:03d}", i) : labels[i];
      const Eigen::VectorXd d = frame_scalar_property(*frames, i, opts.property, "meshes");
      if (d.size() != rest.rows())
        throw std::runtime_error(fmt::format("input 'meshes' frame {} has {} vertices, the model {}", i, d.size(), rest.rows()));
      const WrinkleRealism r = measure_wrinkle_realism(F, rest, fm.landmarks, d, mm_per_unit, o);
      for (const auto& [region, rms] : r.region_rms_mm) m->set(fmt::format("{}_{}_rms_mm", label, region), rms);
      m->set(label + "_face_rms_mm", r.face_rms_mm);
      if (std::isfinite(r.forehead_spacing_mm)) m->set(label + "_forehead_spacing_mm", r.forehead_spacing_mm);
      if (std::isfinite(r.forehead_regularity)) m->set(label + "_forehead_regularity", r.forehead_regularity);
      ctx.check_cancelled();
    }
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(WrinkleRealismNode);

}  // namespace furrow
