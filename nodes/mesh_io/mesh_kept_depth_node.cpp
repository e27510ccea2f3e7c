// mesh.kept_depth: how much of a true per-vertex displacement a result keeps,
// over a sequence of frames (one least-squares slope over all of them, as
// kept_depth.h explains), e.g. wrinkles predicted for a face whose true
// wrinkles are known against those.
#include <fmt/format.h>

#include <algorithm>

#include "graph/registry.h"
#include "nodes/values/mesh.h"
#include "graph/types/metrics.h"
#include "graph/types/sequence.h"
#include "nodes/mesh_io/mesh_properties.h"
#include "nodes/tensorize/kept_depth.h"

namespace furrow {

namespace {

Eigen::VectorXd frame_property(const Sequence& frames, size_t i, const std::string& name, const char* port) {
  try {
    return scalar_property(*frames.item<Mesh>(i), name);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("'{}' frame {}: {}", port, i, e.what()));
  }
}

}  // namespace

class MeshKeptDepthNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("mesh.kept_depth", "1",
                    "How much of a true per-vertex displacement the results keep, over all frames: the "
                    "least-squares slope of result against truth through the origin (kept: 1 all of the depth, "
                    "0.5 furrows half as deep, 0 nothing in the right places) and the RMS error, as the learning's "
                    "vertex-domain measures; per frame too (kept_000, ...).")
        .input("meshes", "seq<mesh>", "the results, each with the property")
        .input("truths", "seq<mesh>", "the truths, frame by frame, of the results' vertex count")
        .output("metrics", "metrics", "kept, rms, truth_rms, result_rms, min_frame_kept, kept_NNN per frame")
        .param_string("property", "displacement", "the results' per-vertex scalar")
        .param_string("truth_property", "displacement", "the truths' per-vertex scalar");
  }
  void compute(ComputeContext& ctx) const override {
    auto results = ctx.in<Sequence>("meshes");
    auto truths = ctx.in<Sequence>("truths");
    if (results->size() == 0) throw std::runtime_error("input 'meshes' is empty");
    if (results->size() != truths->size())
      throw std::runtime_error(fmt::format("input 'meshes' has {} frames, 'truths' {}", results->size(), truths->size()));
    const std::string prop = ctx.params().get_string("property"), truth_prop = ctx.params().get_string("truth_property");
    auto m = std::make_shared<Metrics>();
    KeptDepthSum all;
    double min_kept = 1e300;
    for (size_t i = 0; i < results->size(); ++i) {
      const Eigen::VectorXd e = frame_property(*results, i, prop, "meshes");
      const Eigen::VectorXd t = frame_property(*truths, i, truth_prop, "truths");
      if (e.size() != t.size())
        throw std::runtime_error(fmt::format("frame {}: 'meshes' has {} vertices, 'truths' {}", i, e.size(), t.size()));
      all.add(e, t);
      const double k = kept_depth(e, t).kept;
      m->set(fmt::format("kept_{:03d}", i), k);
      min_kept = std::min(min_kept, k);
    }
    const KeptDepth k = all.result();
    m->set("kept", k.kept);
    m->set("rms", k.rms);
    m->set("truth_rms", k.truth_rms);
    m->set("result_rms", k.estimate_rms);
    m->set("min_frame_kept", min_kept);
    ctx.out("metrics", std::move(m));
  }
};
FURROW_NODE(MeshKeptDepthNode);

}  // namespace furrow
