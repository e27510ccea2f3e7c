// capture.frame_from_mesh: a mesh as a captured frame's coarse face, so the
// fitting and the learned models take faces that come from elsewhere (the
// reference with a target's expression, paper 6.2).
#include "base/geometry/mesh_arrays.h"
#include "graph/api/registry.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/values/mesh.h"

namespace furrow {

class FrameFromMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr Out<FaceFrameValue> kFrame{"frame"};

 public:
  static NodeSpec describe() {
    return NodeSpec("capture.frame_from_mesh", "1",
                    "A face_frame whose coarse face is a mesh's positions (e.g. the reference with a target's "
                    "expression, from transfer.expression), so bilinear.fit and the learned models can take it.")
        .input(kMesh, "a face on the capture/model topology")
        .output(kFrame, "the frame (no thumbnail, no displacement)")
        .param_string("subject", "target", "subject name written into the frame")
        .param_float("time", 0, "frame time, seconds", -1e9, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    auto m = ctx.in(kMesh);
    auto out = std::make_shared<FaceFrameValue>();
    out->frame.subject = ctx.params().get_string("subject");
    out->frame.time = ctx.params().get_float("time");
    out->frame.coarse = positions_of(m->mesh);
    ctx.out(kFrame, std::move(out));
  }
};
FURROW_NODE(FrameFromMeshNode);

}  // namespace furrow
