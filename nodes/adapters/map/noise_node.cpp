// map.noise: the fractal-noise algorithm as a node.
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "nodes/stages/noise/fractal_noise.h"
#include "nodes/values/float_map.h"

namespace furrow {

namespace {

// map.noise's params: the map's size and amplitude around the noise's own
// options (the node's coarsest wavelength, 24 texels, is its own default).
struct NoiseMapOptions {
  int size = 128;
  NoiseParams noise{24, 4, 0.5, 1};
  double amplitude = 1.0;
};

const ParamBinding<NoiseMapOptions>& noise_map_params() {
  using O = NoiseMapOptions;
  using N = NoiseParams;
  static const auto b = ParamBinding<O>()
                            .add("size", &O::size, "map height and width in texels", 1, 8192)
                            .add("feature_size", &O::noise, &N::feature_size, "wavelength of the coarsest octave, in texels", 0.5, 1e6)
                            .add("octaves", &O::noise, &N::octaves, "number of octaves (each halves the wavelength)", 1, 16)
                            .add("persistence", &O::noise, &N::persistence, "amplitude ratio between successive octaves", 0.0, 1.0)
                            .add("amplitude", &O::amplitude, "multiplier applied to the result", -1e9, 1e9)
                            .add("seed", &O::noise, &N::seed, "noise seed", 0, 1e15);
  return b;
}

}  // namespace

class NoiseMapNode final : public Node {
  static constexpr OptionalIn<Scalar> kZ{"z"};
  static constexpr Out<FloatMap> kMap{"map"};

 public:
  static NodeSpec describe() {
    return noise_map_params().declare(NodeSpec("map.noise", "1",
                                               "Fractal gradient-noise map (fBm). With a z input (e.g. a time per frame under foreach) "
                                               "it samples a smoothly evolving 3-D field, one slice per z.")
                                          .input(kZ, "third coordinate of the noise field (in feature sizes); 0 when unconnected")
                                          .output(kMap, "size×size single-channel map, unit peak amplitude"));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
    const NoiseMapOptions o = noise_map_params().read(p);
    facts_of(out, kMap).map_size = o.size;
  }
  void compute(ComputeContext& ctx) const override {
    const NoiseMapOptions o = noise_map_params().read(ctx.params());
    double z = 0;
    if (auto zin = ctx.in(kZ)) z = zin->value;
    const int size = o.size;
    Eigen::MatrixXf m = fractal_noise(size, size, o.noise, z) * float(o.amplitude);
    auto out = std::make_shared<FloatMap>(size, size, 1);
    for (int r = 0; r < size; ++r)
      for (int c = 0; c < size; ++c) out->at(r, c) = m(r, c);
    ctx.out(kMap, std::move(out));
  }
};
FURROW_NODE(NoiseMapNode);

}  // namespace furrow
