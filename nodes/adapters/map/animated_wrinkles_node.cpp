// map.animated_wrinkles: an animation's per-frame wrinkles as engines take
// them (MetaHuman-style wrinkle maps): a few key expressions' displacement
// maps (EXR) and tangent-space normal maps (16-bit PNG) in the target's own
// UV layout, and per-frame blend weights that reproduce every frame's
// wrinkles; how well they do, measured back at the vertices.
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/shared_fit.h"
#include "nodes/stages/tensorize/key_wrinkles.h"
#include "nodes/stages/tensorize/normal_map.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/values/float_map.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

struct AnimatedWrinklesOptions {
  std::string property = "wrinkle";
  int64_t size = 512;
  int64_t keys = 6;
  double tolerance = 0.02;
  double fps = 30;
};

const ParamBinding<AnimatedWrinklesOptions>& animated_wrinkles_params() {
  static const auto b = ParamBinding<AnimatedWrinklesOptions>()
                            .add("property", &AnimatedWrinklesOptions::property, "the per-vertex wrinkle displacement")
                            .add("size", &AnimatedWrinklesOptions::size, "map height and width", 8, 8192)
                            .add("keys", &AnimatedWrinklesOptions::keys, "the most key expressions", 1, 64)
                            .add("tolerance", &AnimatedWrinklesOptions::tolerance,
                                 "stop adding keys once the frames are reproduced this closely (relative RMS)", 0, 1)
                            .add("fps", &AnimatedWrinklesOptions::fps, "frame times where the frames have none", 1e-3, 1e6);
  return b;
}

}  // namespace

class AnimatedWrinklesNode final : public Node {
  static constexpr In<Seq<Mesh>> kFrames{"frames"};
  static constexpr Out<Seq<FloatMap>> kDisplacement{"displacement"};
  static constexpr Out<Seq<FloatMap>> kNormals{"normals"};
  static constexpr Out<Table> kWeights{"weights"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return animated_wrinkles_params().declare(
        NodeSpec("map.animated_wrinkles", "1",
                 "Animated wrinkle maps: key expressions chosen among the frames (the one the keys so far explain "
                 "worst, until `keys` or `tolerance`), each key's wrinkle displacement as a map in the mesh's own UV "
                 "layout (fitted tensorization) and as a tangent-space normal map (glTF's convention, (n+1)/2), and "
                 "per frame the keys' least-squares blend weights. Frame f's wrinkles are sum_k w_fk map_k; how "
                 "closely, sampled back at the vertices, is in the metrics.")
            .input(kFrames, "the wrinkled frames, one topology with UVs, each with the scalar `property`")
            .output(kDisplacement, "one map per key (mesh units along the normal; export .exr)")
            .output(kNormals, "one tangent-space normal map per key, RGB in 0..1 (export .png16: 16-bit PNG)")
            .output(kWeights, "frame, time and one weight per key (the keys' frame numbers name the columns)")
            .output(kMetrics,
                    "wrinkle_maps_keys, wrinkle_maps_rms (reproduced against true, at the vertices, mesh units), "
                    "wrinkle_maps_relative (the same over the wrinkles' RMS), wrinkle_maps_keys_relative (the blend of "
                    "the keys' own vertex values: what the maps add is the rest), wrinkle_maps_worst_frame_relative"));
  }

  void compute(ComputeContext& ctx) const override {
    const AnimatedWrinklesOptions o = animated_wrinkles_params().read(ctx.params());
    const auto frames = ctx.in(kFrames);
    if (frames->size() == 0) throw std::runtime_error("input 'frames' is empty");
    const std::string property = o.property;
    const auto first = frames->item<Mesh>(0);
    if (!first->has_uvs()) {
      // A mesh without a UV layout has no maps to bake into; the run's other
      // outputs (the per-frame meshes, the GLB) do not need them.
      ctx.log().warn("input 'frames': the mesh has no UVs, so there are no wrinkle maps to bake (a target with a UV layout, "
                     "such as ICT-FaceKit's, the procedural face or a textured glTF, has them)");
      auto none = std::make_shared<Sequence>();
      none->elem_type = "float_map";
      auto metrics = std::make_shared<Metrics>();
      metrics->set("wrinkle_maps_keys", 0);
      ctx.out(kDisplacement, none);
      ctx.out(kNormals, std::make_shared<Sequence>(*none));
      ctx.out(kWeights, std::make_shared<Table>());
      ctx.out(kMetrics, std::move(metrics));
      return;
    }
    const Eigen::Index V = Eigen::Index(first->mesh.n_vertices());
    Eigen::MatrixXd D(V, Eigen::Index(frames->size()));
    for (size_t f = 0; f < frames->size(); ++f) {
      const Eigen::VectorXd d = frame_scalar_property(*frames, f, property, "frames");
      if (d.size() != V) throw std::runtime_error(fmt::format("input 'frames' frame {}: {} vertices, frame 0 has {}", f, d.size(), V));
      D.col(Eigen::Index(f)) = d;
    }
    const KeyWrinkles k = choose_key_wrinkles(D, int(o.keys), o.tolerance);
    const int size = int(o.size);
    const auto fit = shared_fit(first->mesh, size);
    auto displacement = std::make_shared<Sequence>(), normals = std::make_shared<Sequence>();
    displacement->elem_type = normals->elem_type = "float_map";
    Eigen::MatrixXd sampled(V, Eigen::Index(k.keys.size()));  // each key's map read back at the vertices
    for (size_t j = 0; j < k.keys.size(); ++j) {
      const Eigen::VectorXd values = D.col(k.keys[j]);
      const std::vector<float> map = fit->encode(values);
      sampled.col(Eigen::Index(j)) = sample_map(first->mesh, map, size, size);
      auto dm = std::make_shared<FloatMap>(size, size, 1);
      dm->data = map;
      dm->mask = fit->raster().mask;
      displacement->push_back(dm);
      const auto key_mesh = frames->item<Mesh>(size_t(k.keys[j]));  // its own shape: the expression the key is
      auto nm = std::make_shared<FloatMap>(size, size, 3);
      nm->data = tangent_normal_map(key_mesh->mesh, fit->raster(), map);
      nm->mask = fit->raster().mask;
      normals->push_back(nm);
    }
    // Every frame as the engine would have it: the maps blended by its weights.
    const Eigen::MatrixXd reproduced = sampled * k.weights.transpose();
    const double total = D.norm(), n = double(D.size());
    double worst = 0;
    for (Eigen::Index f = 0; f < D.cols(); ++f)
      if (const double t = D.col(f).norm(); t > 1e-9 * (total > 0 ? total : 1))
        worst = std::max(worst, (D.col(f) - reproduced.col(f)).norm() / t);
    auto metrics = std::make_shared<Metrics>();
    metrics->set("wrinkle_maps_keys", double(k.keys.size()));
    metrics->set("wrinkle_maps_rms", std::sqrt((D - reproduced).squaredNorm() / n));
    metrics->set("wrinkle_maps_relative", total > 0 ? (D - reproduced).norm() / total : 0.0);
    metrics->set("wrinkle_maps_keys_relative", k.relative_rms);
    metrics->set("wrinkle_maps_worst_frame_relative", worst);
    metrics->set("wrinkle_rms", std::sqrt(D.squaredNorm() / n));

    auto weights = std::make_shared<Table>();
    weights->columns = {"frame", "time"};
    for (int key : k.keys) weights->columns.push_back(fmt::format("key_{:06d}", key));
    for (Eigen::Index f = 0; f < D.cols(); ++f) {
      std::vector<Cell> row = {double(f), frames->time_of(size_t(f)).value_or(double(f) / o.fps)};
      for (Eigen::Index j = 0; j < k.weights.cols(); ++j) row.push_back(k.weights(f, j));
      weights->rows.push_back(std::move(row));
    }
    ctx.log().info(fmt::format("{} key expression(s) (frames {}) reproduce {} frames within {:.1f}% RMS ({:.3g} mesh units; worst "
                               "frame {:.1f}%)", k.keys.size(), fmt::join(k.keys, ", "), D.cols(), 100 * *metrics->find("wrinkle_maps_relative"),
                               *metrics->find("wrinkle_maps_rms"), 100 * worst));
    ctx.out(kDisplacement, std::move(displacement));
    ctx.out(kNormals, std::move(normals));
    ctx.out(kWeights, std::move(weights));
    ctx.out(kMetrics, std::move(metrics));
  }
};
FURROW_NODE(AnimatedWrinklesNode);

}  // namespace furrow
