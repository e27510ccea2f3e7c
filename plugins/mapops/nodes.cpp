// The mapops plugin: masked float-map operations as nodes.
#include <fmt/format.h>
#include <optional>
#include <stdexcept>

#include "graph/api/param_binding.h"
#include "graph/api/plugin.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/float_map.h"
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

namespace {

struct BlurOptions {
  double sigma = 1.0;
};

const ParamBinding<BlurOptions>& blur_params() {
  static const auto b = ParamBinding<BlurOptions>().add("sigma", &BlurOptions::sigma, "standard deviation in texels", 0, 1000);
  return b;
}

}  // namespace

class BlurNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<FloatMap> kMapOut{"map"};

 public:
  static NodeSpec describe() {
    return blur_params().declare(NodeSpec("map.blur", "1", "Masked Gaussian blur: invalid texels neither contribute nor change.")
                                     .input(kMap, "single-channel map")
                                     .output(kMapOut, "blurred map, same mask"));
  }
  void infer(const Params&, const FactsByPort& in, FactsByPort& out) const override {
    if (const StaticFacts* map = facts_of(in, kMap)) facts_of(out, kMapOut).map_size = map->map_size;
  }
  void compute(ComputeContext& ctx) const override {
    const BlurOptions o = blur_params().read(ctx.params());
    ctx.out(kMapOut, from_map(mapops::gaussian_blur(to_map(*ctx.in(kMap), "map.blur"), o.sigma)));
  }
};
FURROW_NODE(BlurNode);

namespace {

struct ResizeOptions {
  int64_t size = 256;
};

const ParamBinding<ResizeOptions>& resize_params() {
  static const auto b = ParamBinding<ResizeOptions>().add("size", &ResizeOptions::size, "output height and width", 1, 16384);
  return b;
}

}  // namespace

class ResizeNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<FloatMap> kMapOut{"map"};

 public:
  static NodeSpec describe() {
    return resize_params().declare(NodeSpec("map.resize", "1", "Resamples a map to size×size (area averaging down, bilinear up).")
                                       .input(kMap, "single-channel map")
                                       .output(kMapOut, "resampled map"));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
    const ResizeOptions o = resize_params().read(p);
    facts_of(out, kMapOut).map_size = int(o.size);
  }
  void compute(ComputeContext& ctx) const override {
    const ResizeOptions o = resize_params().read(ctx.params());
    int s = int(o.size);
    ctx.out(kMapOut, from_map(mapops::resize(to_map(*ctx.in(kMap), "map.resize"), s, s)));
  }
};
FURROW_NODE(ResizeNode);

namespace {

struct DiffOptions {
  bool absolute = false;
};

const ParamBinding<DiffOptions>& diff_params() {
  static const auto b = ParamBinding<DiffOptions>().add("absolute", &DiffOptions::absolute, "take the absolute difference");
  return b;
}

}  // namespace

class DiffNode final : public Node {
  static constexpr In<FloatMap> kA{"a"};
  static constexpr In<FloatMap> kB{"b"};
  static constexpr Out<FloatMap> kMap{"map"};

 public:
  static NodeSpec describe() {
    return diff_params().declare(NodeSpec("map.diff", "1", "Texel-wise a - b (or |a - b|), valid where both are: error heat maps.")
                                     .input(kA, "first map")
                                     .input(kB, "second map, same size")
                                     .output(kMap, "difference"));
  }
  void infer(const Params&, const FactsByPort& in, FactsByPort& out) const override {
    const StaticFacts *a = facts_of(in, kA), *b = facts_of(in, kB);
    const std::optional<int> sa = a ? a->map_size : std::nullopt, sb = b ? b->map_size : std::nullopt;
    if (sa && sb && *sa != *sb) throw std::invalid_argument(fmt::format("a is {0}×{0} and b {1}×{1}: the maps must be one size", *sa, *sb));
    facts_of(out, kMap).map_size = sa ? sa : sb;
  }
  void compute(ComputeContext& ctx) const override {
    const DiffOptions o = diff_params().read(ctx.params());
    ctx.out(kMap, from_map(mapops::difference(to_map(*ctx.in(kA), "map.diff a"), to_map(*ctx.in(kB), "map.diff b"), o.absolute)));
  }
};
FURROW_NODE(DiffNode);

namespace {

struct StatsOptions {
  bool absolute = false;
};

const ParamBinding<StatsOptions>& stats_params() {
  static const auto b = ParamBinding<StatsOptions>().add("absolute", &StatsOptions::absolute, "use |x|, e.g. for per-element errors");
  return b;
}

}  // namespace

class StatsNode final : public Node {
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return stats_params().declare(
        NodeSpec("map.stats", "1", "Statistics of the valid texels: count, mean, sd, min, max, median, rms (of |x| with absolute).")
            .input(kMap, "single-channel map")
            .output(kMetrics, "the statistics"));
  }
  void compute(ComputeContext& ctx) const override {
    const StatsOptions o = stats_params().read(ctx.params());
    auto s = mapops::statistics(to_map(*ctx.in(kMap), "map.stats"), o.absolute);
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
