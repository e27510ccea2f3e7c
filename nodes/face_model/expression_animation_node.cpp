// face.expression_animation: a target expression sequence from keyframes,
// the input of an animation graph (graphs/animate.yaml).
#include <fmt/format.h>

#include "graph/registry.h"
#include "graph/types/matrix.h"
#include "graph/types/sequence.h"
#include "nodes/face_model/expression_animation.h"
#include "nodes/face_model/face_model_value.h"

namespace furrow {

class ExpressionAnimationNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("face.expression_animation", "1",
                    "An expression animation: the weights hold at each keyframe for `hold` frames and ease to the next "
                    "over `transition` frames (smoothstep). A keyframe is written as in face.expression_set "
                    "('browDown_L=1+browDown_R=1', or 'neutral'). Frame times are index/fps.")
        .input("model", "face_model", "the face model (names are checked against it)")
        .output("expressions", "seq<vector>", "one weight vector per frame")
        .param_strings("keyframes", {"neutral"}, "the expressions to pass through, in order")
        .param_int("transition", 8, "frames strictly between two keyframes", 0, 100000)
        .param_int("hold", 2, "frames each keyframe is held", 0, 100000)
        .param_float("fps", 30, "frames per second (frame times)", 1e-3, 1e6);
  }
  void compute(ComputeContext& ctx) const override {
    const FaceModel& fm = ctx.in<FaceModelValue>("model")->model;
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
    const double fps = ctx.params().get_float("fps");
    std::vector<ValuePtr> items;
    std::vector<double> times;
    for (size_t t = 0; t < weights.size(); ++t) {
      items.push_back(std::make_shared<Vector>(weights[t]));
      times.push_back(double(t) / fps);
    }
    ctx.out("expressions", std::make_shared<Sequence>("vector", std::move(items), std::move(times)));
  }
};
FURROW_NODE(ExpressionAnimationNode);

}  // namespace furrow
