// face.expression_animation: a target expression sequence from keyframes,
// the input of an animation graph (graphs/animate.yaml).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "graph/registry.h"
#include "graph/types/matrix.h"
#include "graph/types/sequence.h"
#include "nodes/face_model/expression_animation.h"
#include "nodes/face_model/face_model_value.h"
#include "nodes/performance/performance_file.h"
#include "nodes/performance/track_to_expressions.h"

namespace furrow {

class ExpressionAnimationNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("face.expression_animation", "2",
                    "An expression animation: the weights hold at each keyframe for `hold` frames and ease to the next "
                    "over `transition` frames (smoothstep). A keyframe is written as in face.expression_set "
                    "('browDown_L=1+browDown_R=1', or 'neutral'). Or a captured performance: an ARKit CSV in the Live "
                    "Link Face layout (`performance`), its weights resampled to `fps` and given to the model's "
                    "expressions of the same names (ARKit's BrowInnerUp to ICT's browInnerUp_L and _R). Frame times "
                    "are index/fps.")
        .input("model", "face_model", "the face model (names are checked against it)")
        .output("expressions", "seq<vector>", "one weight vector per frame")
        .param_strings("keyframes", {"neutral"}, "the expressions to pass through, in order")
        .param_int("transition", 8, "frames strictly between two keyframes", 0, 100000)
        .param_int("hold", 2, "frames each keyframe is held", 0, 100000)
        .param_float("fps", 30, "frames per second (frame times)", 1e-3, 1e6)
        .param_path("performance", std::string(""),
                    "an ARKit CSV (Live Link Face: Timecode, BlendShapeCount, EyeBlinkLeft, ...) or a .glb/.gltf "
                    "with a clip of morph weights, to play instead of the keyframes ('' for none)")
        .param_float("timecode_fps", 60, "a CSV performance's timecode rate (what its frame field counts)", 1e-3, 1e6)
        .param_string("clip", std::string(""), "a glTF performance's clip, by name ('': the first that moves morph weights)")
        .param_float("seconds", 0, "play the performance's first this many seconds (0: all)", 0, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    const FaceModel& fm = ctx.in<FaceModelValue>("model")->model;
    const double fps = ctx.params().get_float("fps");
    if (const std::string file = ctx.params().get_string("performance"); !file.empty()) {
      ctx.out("expressions", performance(ctx, fm, file, fps));
      return;
    }
    std::vector<Eigen::VectorXd> keys;
    const auto entries = ctx.params().get_strings("keyframes");
    for (size_t k = 0; k < entries.size(); ++k) {
      try {
        keys.push_back(expression_from_entry(fm, entries[k]));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("keyframes[{}]: {}", k, e.what()));
      }
    }
    const auto weights = keyframe_expressions(keys, int(ctx.params().get_int("transition")), int(ctx.params().get_int("hold")));
    std::vector<ValuePtr> items;
    std::vector<double> times;
    for (size_t t = 0; t < weights.size(); ++t) {
      items.push_back(std::make_shared<Vector>(weights[t]));
      times.push_back(double(t) / fps);
    }
    ctx.out("expressions", std::make_shared<Sequence>("vector", std::move(items), std::move(times)));
  }

 private:
  // The captured weights at `fps`, in the model's expression order.
  static std::shared_ptr<Sequence> performance(ComputeContext& ctx, const FaceModel& fm, const std::string& file, double fps) {
    std::vector<std::string> warnings, unused;
    WeightTrack track =
        resample(read_performance(file, {ctx.params().get_float("timecode_fps"), ctx.params().get_string("clip")}, warnings), fps);
    for (const std::string& w : warnings) ctx.log().warn(w);
    keep_first_seconds(track, ctx.params().get_float("seconds"), fps);
    const Eigen::MatrixXd w = track_to_expressions(track, fm.expression_names, unused);
    if (!unused.empty())
      ctx.log().warn(fmt::format("{}: {} blendshape(s) move in the performance that the model '{}' has no expression for: {}", file,
                                 unused.size(), fm.name, fmt::join(unused, ", ")));
    ctx.log().info(fmt::format("{}: {} frames at {:g} fps ({:.2f} s)", file, w.rows(), fps, track.times.empty() ? 0.0 : track.times.back()));
    std::vector<ValuePtr> items;
    for (Eigen::Index f = 0; f < w.rows(); ++f) items.push_back(std::make_shared<Vector>(Eigen::VectorXd(w.row(f).transpose())));
    return std::make_shared<Sequence>("vector", std::move(items), track.times);
  }
};
FURROW_NODE(ExpressionAnimationNode);

}  // namespace furrow
