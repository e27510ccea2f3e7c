// bilinear.neutral_frame: a fitted frame with the model's neutral expression
// (Ŝ_n's vectors), for what a subject's neutral face predicts (e.g. the
// neutral wrinkle map map.static_skin keeps where the face does not deform).
#include <fmt/format.h>

#include "graph/api/registry.h"
#include "nodes/values/bilinear_value.h"
#include "nodes/values/face_frame_value.h"

namespace furrow {

class NeutralFrameNode final : public Node {
  static constexpr In<BilinearModelValue> kBilinear{"bilinear"};
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr Out<FaceFrameValue> kFrameOut{"frame"};

 public:
  static NodeSpec describe() {
    return NodeSpec("bilinear.neutral_frame", "1",
                    "A fitted frame with its expression vector replaced by the bilinear model's neutral (the w_exp of Ŝ_n), "
                    "its identity and everything else kept: wen.predict on it gives the subject's neutral wrinkle map.")
        .input(kBilinear, "the bilinear model the frame was fitted in")
        .input(kFrame, "a frame fitted by bilinear.fit")
        .output(kFrameOut, "the frame with the neutral expression");
  }
  void compute(ComputeContext& ctx) const override {
    auto bm = ctx.in(kBilinear);
    auto f = ctx.in(kFrame);
    if (f->fit_identity.size() == 0 || f->fit_expression.size() == 0)
      throw std::runtime_error(fmt::format("frame {} of {} is not fitted (run bilinear.fit first)", f->frame.source_frame, f->frame.subject));
    const Eigen::VectorXd neutral = bm->model.u_exp.row(bm->model.neutral_expression).transpose();
    if (neutral.size() != f->fit_expression.size())
      throw std::runtime_error(fmt::format("frame {} of {} has {} expression weights, the bilinear model {}: fit it in this model",
                                           f->frame.source_frame, f->frame.subject, f->fit_expression.size(), neutral.size()));
    auto out = std::make_shared<FaceFrameValue>(*f);
    out->fit_expression = neutral;
    ctx.out(kFrameOut, std::move(out));
  }
};
FURROW_NODE(NeutralFrameNode);

}  // namespace furrow
