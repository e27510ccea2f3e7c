// face.expression_animation: a target expression sequence from keyframes,
// the input of an animation graph (graphs/animate.yaml).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/face_model/expression_animation.h"
#include "nodes/values/face_model_value.h"
#include "nodes/adapters/shared/animation_params.h"
#include "nodes/stages/performance/track_to_expressions.h"

namespace furrow {

class ExpressionAnimationNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Seq<Vector>> kExpressions{"expressions"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("face.expression_animation", "2",
                  "An expression animation: the weights hold at each keyframe for `hold` frames and ease to the next "
                  "over `transition` frames (smoothstep). A keyframe is written as in face.expression_set "
                  "('browDown_L=1+browDown_R=1', or 'neutral'). Or a captured performance (`performance`): an ARKit CSV in the Live "
                  "Link Face layout, or a glTF/GLB clip of morph weights (a rigged face's animation), its weights resampled to `fps` and given to the model's "
                  "expressions of the same names (ARKit's BrowInnerUp to ICT's browInnerUp_L and _R). Frame times "
                  "are index/fps.");
    spec.input(kModel, "the face model (names are checked against it)")
        .output(kExpressions, "one weight vector per frame");
    return animation_params().declare(spec);
  }
  void compute(ComputeContext& ctx) const override {
    const FaceModel& fm = ctx.in(kModel)->model;
    const AnimationParams a = animation_params().read(ctx.params());
    const double fps = a.fps;
    if (const auto track = performance_param(ctx, a)) {
      ctx.out(kExpressions, performance(ctx, fm, *track, a.performance, fps));
      return;
    }
    std::vector<Eigen::VectorXd> keys;
    const auto& entries = a.keyframes;
    for (size_t k = 0; k < entries.size(); ++k) {
      try {
        keys.push_back(expression_from_entry(fm, entries[k]));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("keyframes[{}]: {}", k, e.what()));
      }
    }
    const auto weights = keyframe_expressions(keys, a.transition, a.hold);
    std::vector<ValuePtr> items;
    std::vector<double> times;
    for (size_t t = 0; t < weights.size(); ++t) {
      items.push_back(std::make_shared<Vector>(weights[t]));
      times.push_back(double(t) / fps);
    }
    ctx.out(kExpressions, std::make_shared<Sequence>("vector", std::move(items), std::move(times)));
  }

 private:
  // The captured weights at `fps`, in the model's expression order.
  static std::shared_ptr<Sequence> performance(ComputeContext& ctx, const FaceModel& fm, const WeightTrack& track, const std::string& file,
                                               double fps) {
    std::vector<std::string> unused;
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
