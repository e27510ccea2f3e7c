// capture.frame_from_mesh: a mesh as a captured frame's coarse face, so the
// fitting and the learned models take faces that come from elsewhere (the
// reference with a target's expression, paper 6.2).
#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct FrameFromMeshOptions {
  std::string subject = "target";
  double time = 0;
};

const ParamBinding<FrameFromMeshOptions>& frame_from_mesh_params() {
  static const auto b = ParamBinding<FrameFromMeshOptions>()
                            .add("subject", &FrameFromMeshOptions::subject, "subject name written into the frame")
                            .add("time", &FrameFromMeshOptions::time, "frame time, seconds", -1e9, 1e9);
  return b;
}

}  // namespace

class FrameFromMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr Out<FaceFrameValue> kFrame{"frame"};

 public:
  static NodeSpec describe() {
    return frame_from_mesh_params().declare(
        NodeSpec("capture.frame_from_mesh", "1",
                 "A face_frame whose coarse face is a mesh's positions (e.g. the reference with a target's "
                 "expression, from transfer.expression), so bilinear.fit and the learned models can take it.")
            .input(kMesh, "a face on the capture/model topology")
            .output(kFrame, "the frame (no thumbnail, no displacement)"));
  }
  void compute(ComputeContext& ctx) const override {
    const FrameFromMeshOptions o = frame_from_mesh_params().read(ctx.params());
    auto m = ctx.in(kMesh);
    auto out = std::make_shared<FaceFrameValue>();
    out->frame.subject = o.subject;
    out->frame.time = o.time;
    out->frame.coarse = positions_of(m->mesh);
    ctx.out(kFrame, std::move(out));
  }
};
FURROW_NODE(FrameFromMeshNode);

}  // namespace furrow
