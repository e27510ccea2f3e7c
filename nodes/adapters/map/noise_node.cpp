// map.noise: the fractal-noise algorithm as a node.
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "nodes/values/float_map.h"
#include "nodes/stages/noise/fractal_noise.h"

namespace furrow {

class NoiseMapNode final : public Node {
  static constexpr OptionalIn<Scalar> kZ{"z"};
  static constexpr Out<FloatMap> kMap{"map"};

 public:
  static NodeSpec describe() {
    return NodeSpec("map.noise", "1",
                    "Fractal gradient-noise map (fBm). With a z input (e.g. a time per frame under foreach) "
                    "it samples a smoothly evolving 3-D field, one slice per z.")
        .input(kZ, "third coordinate of the noise field (in feature sizes); 0 when unconnected")
        .output(kMap, "size×size single-channel map, unit peak amplitude")
        .param_int("size", 128, "map height and width in texels", 1, 8192)
        .param_float("feature_size", 24, "wavelength of the coarsest octave, in texels", 0.5, 1e6)
        .param_int("octaves", 4, "number of octaves (each halves the wavelength)", 1, 16)
        .param_float("persistence", 0.5, "amplitude ratio between successive octaves", 0.0, 1.0)
        .param_float("amplitude", 1.0, "multiplier applied to the result", -1e9, 1e9)
        .param_int("seed", 1, "noise seed", 0, 1e15);
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override { out["map"].map_size = int(p.get_int("size")); }
  void compute(ComputeContext& ctx) const override {
    const Params& p = ctx.params();
    NoiseParams np;
    np.feature_size = p.get_float("feature_size");
    np.octaves = int(p.get_int("octaves"));
    np.persistence = p.get_float("persistence");
    np.seed = uint64_t(p.get_int("seed"));
    double z = 0;
    if (auto zin = ctx.in(kZ)) z = zin->value;
    int size = int(p.get_int("size"));
    Eigen::MatrixXf m = fractal_noise(size, size, np, z) * float(p.get_float("amplitude"));
    auto out = std::make_shared<FloatMap>(size, size, 1);
    for (int r = 0; r < size; ++r)
      for (int c = 0; c < size; ++c) out->at(r, c) = m(r, c);
    ctx.out(kMap, std::move(out));
  }
};
FURROW_NODE(NoiseMapNode);

}  // namespace furrow
