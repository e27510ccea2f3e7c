// The mapops plugin: masked float-map operations as nodes.
#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "graph/api/plugin.h"
#include "graph/api/registry.h"
#include "nodes/values/float_map.h"
#include "graph/api/types/metrics.h"
#include "plugins/mapops/map_ops.h"

namespace furrow {

namespace {
mapops::Map to_map(const FloatMap& m, const std::string& what) {
  if (m.channels != 1) throw std::runtime_error(what + ": mapops works on single-channel maps, got " + std::to_string(m.channels));
  return mapops::Map{m.height, m.width, m.data, m.mask};
}
std::shared_ptr<FloatMap> from_map(mapops::Map m) {
  auto out = std::make_shared<FloatMap>();
  out->height = m.rows;
  out->width = m.cols;
  out->channels = 1;
  out->data = std::move(m.data);
  out->mask = std::move(m.mask);
  return out;
}
}  // namespace

class BlurNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<FloatMap> kMapOut{"map"};

 public:
  static NodeSpec describe() {
    return NodeSpec("map.blur", "1", "Masked Gaussian blur: invalid texels neither contribute nor change.")
        .input(kMap, "single-channel map")
        .output(kMapOut, "blurred map, same mask")
        .param_float("sigma", 1.0, "standard deviation in texels", 0, 1000);
  }
  void infer(const Params&, const FactsByPort& in, FactsByPort& out) const override {
    if (auto it = in.find("map"); it != in.end()) out["map"].map_size = it->second.map_size;
  }
  void compute(ComputeContext& ctx) const override {
    ctx.out(kMapOut, from_map(mapops::gaussian_blur(to_map(*ctx.in(kMap), "map.blur"), ctx.params().get_float("sigma"))));
  }
};
FURROW_NODE(BlurNode);

class ResizeNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<FloatMap> kMapOut{"map"};

 public:
  static NodeSpec describe() {
    return NodeSpec("map.resize", "1", "Resamples a map to size×size (area averaging down, bilinear up).")
        .input(kMap, "single-channel map")
        .output(kMapOut, "resampled map")
        .param_int("size", 256, "output height and width", 1, 16384);
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override { out["map"].map_size = int(p.get_int("size")); }
  void compute(ComputeContext& ctx) const override {
    int s = int(ctx.params().get_int("size"));
    ctx.out(kMapOut, from_map(mapops::resize(to_map(*ctx.in(kMap), "map.resize"), s, s)));
  }
};
FURROW_NODE(ResizeNode);

class DiffNode final : public Node {
  static constexpr In<FloatMap> kA{"a"};
  static constexpr In<FloatMap> kB{"b"};
  static constexpr Out<FloatMap> kMap{"map"};

 public:
  static NodeSpec describe() {
    return NodeSpec("map.diff", "1", "Texel-wise a - b (or |a - b|), valid where both are: error heat maps.")
        .input(kA, "first map")
        .input(kB, "second map, same size")
        .output(kMap, "difference")
        .param_bool("absolute", false, "take the absolute difference");
  }
  void infer(const Params&, const FactsByPort& in, FactsByPort& out) const override {
    auto a = in.find("a"), b = in.find("b");
    const std::optional<int> sa = a == in.end() ? std::nullopt : a->second.map_size, sb = b == in.end() ? std::nullopt : b->second.map_size;
    if (sa && sb && *sa != *sb) throw std::invalid_argument(fmt::format("a is {0}×{0} and b {1}×{1}: the maps must be one size", *sa, *sb));
    out["map"].map_size = sa ? sa : sb;
  }
  void compute(ComputeContext& ctx) const override {
    ctx.out(kMap, from_map(mapops::difference(to_map(*ctx.in(kA), "map.diff a"),
                                               to_map(*ctx.in(kB), "map.diff b"),
                                               ctx.params().get_bool("absolute"))));
  }
};
FURROW_NODE(DiffNode);

class StatsNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return NodeSpec("map.stats", "1",
                    "Statistics of the valid texels: count, mean, sd, min, max, median, rms (of |x| with absolute).")
        .input(kMap, "single-channel map")
        .output(kMetrics, "the statistics")
        .param_bool("absolute", false, "use |x|, e.g. for per-element errors");
  }
  void compute(ComputeContext& ctx) const override {
    auto s = mapops::statistics(to_map(*ctx.in(kMap), "map.stats"), ctx.params().get_bool("absolute"));
    auto m = std::make_shared<Metrics>();
    m->set("count", s.count);
    m->set("mean", s.mean);
    m->set("sd", s.sd);
    m->set("min", s.min);
    m->set("max", s.max);
    m->set("median", s.median);
    m->set("rms", s.rms);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(StatsNode);

}  // namespace furrow

FURROW_PLUGIN("mapops", "Masked float-map operations: blur, resize, difference, statistics")
