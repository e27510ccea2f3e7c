// map.region_gain: per-region control of how strongly wrinkles appear (the
// paper's limitation 1): a predicted wrinkle map scaled per named face
// region (face_regions.h, placed from the model's landmarks, soft borders),
// before synthesis and transfer.
#include <fmt/format.h>

#include "graph/api/registry.h"
#include "nodes/values/face_model_value.h"
#include "nodes/stages/face_model/face_regions.h"
#include "nodes/adapters/shared/region_gains_param.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/values/float_map.h"
#include "base/geometry/mesh_arrays.h"

namespace furrow {

class RegionGainNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<FloatMap> kMapOut{"map"};
  static constexpr Out<FloatMap> kGainMap{"gain_map"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("map.region_gain", "1",
                    "Scales a wrinkle map per named face region: forehead, glabella, crows_feet_L/R, under_eye_L/R, "
                    "nasolabial_L/R, cheek_L/R, chin (L: the subject's left), placed from the model's 68 landmarks on "
                    "its mean face with soft borders 0.08 inter-ocular distances wide (about 5 mm): a region's core "
                    "takes its gain, the band blends to 1 outside it, overlapping borders add their changes. With no "
                    "gains the map passes unchanged.");
    spec.input(kMap, "a wrinkle map in the model's UV layout (wen.predict's)")
        .input(kModel, "the face model the map belongs to (its landmarks and UVs place the regions)")
        .output(kMapOut, "the map with the gains applied")
        .output(kGainMap, "the gain at each texel (1 where none applies)");
    return gains_params("the gains").declare(spec);
  }
  // At validate: a gain for a region that does not exist, or no region=gain
  // entry, is reported at the node's line before anything runs.
  void infer(const Params& p, const FactsByPort& in, FactsByPort& out) const override {
    region_gains_param(p);  // std::invalid_argument: at the node's line
    if (const StaticFacts* map = facts_of(in, kMap)) facts_of(out, kMapOut) = facts_of(out, kGainMap) = *map;
  }
  void compute(ComputeContext& ctx) const override {
    auto in = ctx.in(kMap);
    const FaceModel& fm = ctx.in(kModel)->model;
    const auto gains = region_gains_param(ctx.params());
    auto gain_map = std::make_shared<FloatMap>(in->height, in->width, 1, 1.f);
    gain_map->mask = in->mask;
    if (gains.empty()) {
      ctx.out(kMapOut, in);
      ctx.out(kGainMap, std::move(gain_map));
      return;
    }
    if (in->channels != 1) throw std::runtime_error(fmt::format("input 'map' has {} channels; a wrinkle map has 1", in->channels));
    Eigen::VectorXd field;
    try {
      field = region_gain_field(face_regions(positions_of(fm.neutral), fm.landmarks), gains);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("param 'gains': {}", e.what()));
    }
    const UvRaster raster = rasterize_uv(fm.neutral, in->height, in->width);
    const std::vector<float> g = values_to_map(raster, field);
    const std::vector<float> reached = values_to_map(raster, Eigen::VectorXd::Ones(field.size()));
    auto out = std::make_shared<FloatMap>(*in);
    for (size_t t = 0; t < g.size(); ++t) {
      // Texels no triangle reaches (outside the UV islands and their padding) keep their value.
      const float gt = reached[t] > 0.5f ? g[t] : 1.f;
      out->data[t] *= gt;
      gain_map->data[t] = gt;
    }
    ctx.out(kMapOut, std::move(out));
    ctx.out(kGainMap, std::move(gain_map));
  }
};
FURROW_NODE(RegionGainNode);

}  // namespace furrow
