// mesh.frame_change: each frame's per-vertex change of a property from the
// frame before, as a property of its own, so that flicker can be seen
// (rendered with a small range) rather than only measured: the paper's
// Fig. 9 shows Eq. 14 flickering where Eq. 15 does not, and at the wrinkle
// maps' ±0.3 mm a 0.02 mm flicker is lost in the skin's texture. From the
// first frame instead, it shows what each expression adds to the neutral
// (Fig. 17: whether anything changes where the face does not move).
#include <cmath>
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

struct MeshFrameChangeOptions {
  std::string property = "wrinkle";
  std::string from = "previous";
};

const ParamBinding<MeshFrameChangeOptions>& mesh_frame_change_params() {
  static const auto b = ParamBinding<MeshFrameChangeOptions>()
                            .add("property", &MeshFrameChangeOptions::property, "the frames' per-vertex scalar")
                            .choice("from", &MeshFrameChangeOptions::from, {"previous", "first"}, "the frame each frame's change is from");
  return b;
}

}  // namespace

class MeshFrameChangeNode final : public Node {
  static constexpr In<Seq<Mesh>> kFrames{"frames"};
  static constexpr Out<Seq<Mesh>> kFramesOut{"frames"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return mesh_frame_change_params().declare(
        NodeSpec("mesh.frame_change", "1",
                 "Each frame with a per-vertex property `change`: its `property` minus the previous frame's (0 on the "
                 "first frame), to render flicker (render.mesh property: change, a small range) and measure it; or "
                 "minus the first frame's (from: first), what each expression adds to a neutral first frame.")
            .input(kFrames, "frames of one topology, each with the property (e.g. transfer.wrinkles' frames)")
            .output(kFramesOut, "the same frames with the scalar property 'change'")
            .output(kMetrics, "change_rms (the mean over frames after the first of each one's RMS change), change_rms_max"));
  }
  void compute(ComputeContext& ctx) const override {
    const MeshFrameChangeOptions o = mesh_frame_change_params().read(ctx.params());
    const auto frames = ctx.in(kFrames);
    const std::string prop = o.property;
    const bool from_first = o.from == "first";
    Eigen::VectorXd last;
    double sum = 0, worst = 0;
    for (size_t f = 0; f < frames->size(); ++f) {
      ctx.check_cancelled();
      const auto frame = frames->item<Mesh>(f);
      const Eigen::VectorXd now = frame_scalar_property(*frames, f, prop, "frames");
      if (f && now.size() != last.size())
        throw std::runtime_error(fmt::format("input 'frames' frame {}: {} vertices, {} {}", f, now.size(),
                                             from_first ? "the first frame" : "the frame before", last.size()));
      const Eigen::VectorXd change = f ? Eigen::VectorXd(now - last) : Eigen::VectorXd::Zero(now.size());
      if (f) {
        const double rms = std::sqrt(change.squaredNorm() / double(std::max<Eigen::Index>(1, change.size())));
        sum += rms, worst = std::max(worst, rms);
      }
      auto out = std::make_shared<Mesh>(*frame);
      const auto h = out->add_scalar_property("change");
      for (auto v : out->mesh.vertices()) out->mesh.property(h, v) = change[v.idx()];
      ctx.append_frame(kFramesOut, std::move(out), frames->time_of(f));
      if (!from_first || f == 0) last = now;
    }
    auto m = std::make_shared<Metrics>();
    m->set("change_rms", frames->size() > 1 ? sum / double(frames->size() - 1) : 0.0);
    m->set("change_rms_max", worst);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(MeshFrameChangeNode);

}  // namespace furrow
