// map.static_skin: an expression's wrinkle map keeps the subject's neutral
// map where the coarse face does not deform (static_skin.h says why).
#include <fmt/format.h>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/tensorize/static_skin.h"
#include "nodes/values/float_map.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {
const ParamBinding<StaticSkinOptions>& static_skin_params() {
  using O = StaticSkinOptions;
  static const auto binding = ParamBinding<O>()
      .add("strain_from", &O::strain_from, "strain (largest principal stretch's |λ − 1|) at and below which the neutral's map is kept",
           0, 10)
      .add("strain_to", &O::strain_to, "strain at and above which the frame's own map is kept (smooth between); 0: the frame's "
           "map everywhere (the paper's prediction)", 0, 10);
  return binding;
}
}  // namespace

class StaticSkinNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr In<FloatMap> kNeutralMap{"neutral_map"};
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr In<Mesh> kNeutral{"neutral"};
  static constexpr Out<FloatMap> kMapOut{"map"};
  static constexpr Out<FloatMap> kGate{"gate"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return static_skin_params().declare(
        NodeSpec("map.static_skin", "1",
                 "An expression's wrinkle map with the subject's neutral map kept where the coarse face does not deform: per vertex "
                 "the strain between the neutral and the frame's coarse faces gives a gate (0 below strain_from, 1 above strain_to, "
                 "smooth between), and the map is neutral + gate · (map − neutral). A predicted map otherwise changes the fine "
                 "texture everywhere with the expression (shimmer where nothing moves); skin wrinkles only where it is compressed "
                 "or stretched.")
            .input(kMap, "the frame's wrinkle map (wen.predict's) in the model's UV layout")
            .input(kNeutralMap, "the same subject's neutral wrinkle map (wen.predict on bilinear.neutral_frame)")
            .input(kMesh, "the frame's coarse face on the model's topology (bilinear.reconstruct)")
            .input(kNeutral, "the neutral coarse face on the same topology, with UVs (bilinear.reconstruct, expression neutral)")
            .output(kMapOut, "the map, the neutral's where the face does not deform")
            .output(kGate, "per texel, 0: the neutral's map, 1: the frame's")
            .output(kMetrics, "static_share (the valid texels' mean 1 − gate) and strain_max"));
  }
  void infer(const Params& p, const FactsByPort& in, FactsByPort& out) const override {
    (void)static_skin_gate(Eigen::VectorXd(), static_skin_params().read(p));  // std::invalid_argument: at the node's line
    if (const StaticFacts* map = facts_of(in, kMap)) facts_of(out, kMapOut) = facts_of(out, kGate) = *map;
  }
  void compute(ComputeContext& ctx) const override {
    auto map = ctx.in(kMap);
    auto neutral_map = ctx.in(kNeutralMap);
    const TriMesh& neutral = ctx.in(kNeutral)->mesh;
    const TriMesh& frame = ctx.in(kMesh)->mesh;
    if (map->channels != 1 || neutral_map->channels != 1)
      throw std::runtime_error(fmt::format("inputs 'map' and 'neutral_map' have {} and {} channels; a wrinkle map has 1", map->channels,
                                           neutral_map->channels));
    if (map->height != neutral_map->height || map->width != neutral_map->width)
      throw std::runtime_error(fmt::format("input 'map' is {}×{}, 'neutral_map' {}×{}: predict both with one VAE", map->height, map->width,
                                           neutral_map->height, neutral_map->width));
    if (frame.n_vertices() != neutral.n_vertices())
      throw std::runtime_error(fmt::format("input 'mesh' has {} vertices, 'neutral' {}: both must be on the model's topology",
                                           frame.n_vertices(), neutral.n_vertices()));
    StaticSkin s;
    try {
      s = keep_static_skin(neutral, positions_of(frame), map->data, neutral_map->data, map->height, map->width,
                           static_skin_params().read(ctx.params()));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    auto out = std::make_shared<FloatMap>(*map);
    out->data = std::move(s.map);
    auto gate = std::make_shared<FloatMap>(map->height, map->width, 1);
    gate->data = s.gate;
    gate->mask = map->mask;
    double kept = 0, valid = 0;
    for (int y = 0; y < map->height; ++y)
      for (int x = 0; x < map->width; ++x)
        if (map->valid(y, x)) kept += 1 - s.gate[size_t(y) * size_t(map->width) + size_t(x)], valid += 1;
    auto metrics = std::make_shared<Metrics>();
    metrics->set("static_share", valid > 0 ? kept / valid : 0);
    metrics->set("strain_max", s.strain.size() ? s.strain.maxCoeff() : 0);
    ctx.out(kMapOut, std::move(out));
    ctx.out(kGate, std::move(gate));
    ctx.out(kMetrics, std::move(metrics));
  }
};
FURROW_NODE(StaticSkinNode);

}  // namespace furrow
