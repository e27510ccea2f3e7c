// mesh.kept_depth: how much of a true per-vertex displacement a result keeps,
// over a sequence of frames (one least-squares slope over all of them, as
// kept_depth.h explains), e.g. wrinkles predicted for a face whose true
// wrinkles are known against those.
#include <algorithm>
#include <fmt/format.h>

#include "base/geometry/kept_depth.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

struct MeshKeptDepthOptions {
  std::string property = "displacement";
  std::string truth_property = "displacement";
};

const ParamBinding<MeshKeptDepthOptions>& mesh_kept_depth_params() {
  static const auto b = ParamBinding<MeshKeptDepthOptions>()
                            .add("property", &MeshKeptDepthOptions::property, "the results' per-vertex scalar")
                            .add("truth_property", &MeshKeptDepthOptions::truth_property, "the truths' per-vertex scalar");
  return b;
}

}  // namespace

class MeshKeptDepthNode final : public Node {
  static constexpr In<Seq<Mesh>> kMeshes{"meshes"};
  static constexpr In<Seq<Mesh>> kTruths{"truths"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return mesh_kept_depth_params().declare(
        NodeSpec("mesh.kept_depth", "2",
                 "How much of a true per-vertex displacement the results keep, over all frames: the "
                 "least-squares slope of result against truth through the origin (kept: 1 all of the depth, "
                 "0.5 furrows half as deep, 0 nothing in the right places) and the RMS error, as the learning's "
                 "vertex-domain measures; per frame too (kept_000, result_rms_000, truth_rms_000, ...), with the "
                 "range of result RMS over truth RMS across frames and whether each RMS rises frame to frame "
                 "(e.g. over ages in order).")
            .input(kMeshes, "the results, each with the property")
            .input(kTruths, "the truths, frame by frame, of the results' vertex count")
            .output(kMetrics,
                    "kept, rms, truth_rms, result_rms, min_frame_kept, rms_ratio_min, rms_ratio_max, result_rms_rising, "
                    "truth_rms_rising (1 or 0), and kept_NNN, result_rms_NNN, truth_rms_NNN per frame"));
  }
  void compute(ComputeContext& ctx) const override {
    const MeshKeptDepthOptions o = mesh_kept_depth_params().read(ctx.params());
    auto results = ctx.in(kMeshes);
    auto truths = ctx.in(kTruths);
    if (results->size() == 0) throw std::runtime_error("input 'meshes' is empty");
    if (results->size() != truths->size())
      throw std::runtime_error(fmt::format("input 'meshes' has {} frames, 'truths' {}", results->size(), truths->size()));
    const std::string prop = o.property, truth_prop = o.truth_property;
    auto m = std::make_shared<Metrics>();
    KeptDepthSum all;
    double min_kept = 1e300, ratio_min = 1e300, ratio_max = -1e300, last_result = -1, last_truth = -1;
    bool result_rising = true, truth_rising = true;
    for (size_t i = 0; i < results->size(); ++i) {
      const Eigen::VectorXd e = frame_scalar_property(*results, i, prop, "meshes");
      const Eigen::VectorXd t = frame_scalar_property(*truths, i, truth_prop, "truths");
      if (e.size() != t.size())
        throw std::runtime_error(fmt::format("frame {}: 'meshes' has {} vertices, 'truths' {}", i, e.size(), t.size()));
      all.add(e, t);
      const KeptDepth one = kept_depth(e, t);
      m->set(fmt::format("kept_{:03d}", i), one.kept);
      m->set(fmt::format("result_rms_{:03d}", i), one.estimate_rms);
      m->set(fmt::format("truth_rms_{:03d}", i), one.truth_rms);
      min_kept = std::min(min_kept, one.kept);
      if (one.truth_rms > 0) {
        ratio_min = std::min(ratio_min, one.estimate_rms / one.truth_rms);
        ratio_max = std::max(ratio_max, one.estimate_rms / one.truth_rms);
      }
      result_rising = result_rising && one.estimate_rms > last_result;
      truth_rising = truth_rising && one.truth_rms > last_truth;
      last_result = one.estimate_rms, last_truth = one.truth_rms;
    }
    const KeptDepth k = all.result();
    m->set("kept", k.kept);
    m->set("rms", k.rms);
    m->set("truth_rms", k.truth_rms);
    m->set("result_rms", k.estimate_rms);
    m->set("min_frame_kept", min_kept);
    if (ratio_max >= 0) m->set("rms_ratio_min", ratio_min), m->set("rms_ratio_max", ratio_max);
    m->set("result_rms_rising", result_rising ? 1 : 0);
    m->set("truth_rms_rising", truth_rising ? 1 : 0);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(MeshKeptDepthNode);

}  // namespace furrow
