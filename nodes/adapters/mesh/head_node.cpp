// mesh.close_into_head: a face mesh closed into a whole head
// (procedural_head.h), the test subject for whole-head targets.
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/stages/face_model/procedural_head.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct CloseIntoHeadOptions {
  int64_t rings = 12;
};

const ParamBinding<CloseIntoHeadOptions>& close_into_head_params() {
  static const auto b = ParamBinding<CloseIntoHeadOptions>().add("rings", &CloseIntoHeadOptions::rings,
                                                                 "rings of new vertices between the rim and the pole", 1, 1000);
  return b;
}

}  // namespace

class CloseIntoHeadNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr Out<Mesh> kMeshOut{"mesh"};

 public:
  static NodeSpec describe() {
    return close_into_head_params().declare(
        NodeSpec("mesh.close_into_head", "2",
                 "A face mesh closed into a whole head: its outer rim swept back over an ellipsoid to a pole behind "
                 "the skull (scalp, temples, back of the head, under the jaw), one connected surface with the face's "
                 "winding; the face's vertices keep their indices, so its landmarks still hold. A scanned head's "
                 "shape, made from the bundled face, for trying what a whole head does to a graph.")
            .input(kMesh, "the face (one outer rim; eyes and mouth stay open)")
            .output(kMeshOut, "the head (the face's properties are not carried over)"));
  }
  void compute(ComputeContext& ctx) const override {
    const CloseIntoHeadOptions o = close_into_head_params().read(ctx.params());
    auto out = std::make_shared<Mesh>();
    out->mesh = close_into_head(ctx.in(kMesh)->mesh, int(o.rings));
    ctx.out(kMeshOut, std::move(out));
  }
};
FURROW_NODE(CloseIntoHeadNode);

}  // namespace furrow
