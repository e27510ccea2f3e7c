// bilinear.reconstruct: the bilinear model's face for a fitted frame's
// vectors (paper 6.2: Ŝ_e from w̃_id and w̃_exp, or Ŝ_n with the neutral
// expression), on the model's topology with its UVs, in model space.
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/values/bilinear_value.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct ReconstructBilinearOptions {
  std::string expression = "fitted";
};

const ParamBinding<ReconstructBilinearOptions>& reconstruct_bilinear_params() {
  static const auto b = ParamBinding<ReconstructBilinearOptions>().choice(
      "expression", &ReconstructBilinearOptions::expression, {"fitted", "neutral"}, "the frame's fitted expression, or the neutral one");
  return b;
}

}  // namespace

class ReconstructBilinearNode final : public Node {
  static constexpr In<BilinearModelValue> kBilinear{"bilinear"};
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr In<Mesh> kTopology{"topology"};
  static constexpr Out<Mesh> kMesh{"mesh"};

 public:
  static NodeSpec describe() {
    return reconstruct_bilinear_params().declare(
        NodeSpec("bilinear.reconstruct", "1",
                 "The bilinear model's face C_r ×2 w_id ×3 w_exp for a fitted frame (Ŝ_e), or with the neutral "
                 "expression (Ŝ_n), as a mesh on the model's topology (UVs kept), in model space. Run it with "
                 "foreach over frames.")
            .input(kBilinear, "the bilinear model")
            .input(kFrame, "a frame fitted by bilinear.fit")
            .input(kTopology, "the model's topology (e.g. the face model's neutral)")
            .output(kMesh, "the reconstructed face"));
  }
  void compute(ComputeContext& ctx) const override {
    const ReconstructBilinearOptions o = reconstruct_bilinear_params().read(ctx.params());
    auto bm = ctx.in(kBilinear);
    auto f = ctx.in(kFrame);
    auto topo = ctx.in(kTopology);
    if (f->fit_identity.size() == 0)
      throw std::runtime_error(fmt::format("frame {} of {} is not fitted (run bilinear.fit first)", f->frame.source_frame, f->frame.subject));
    if (size_t(bm->model.vertices) != topo->mesh.n_vertices())
      throw std::runtime_error(fmt::format("the bilinear model has {} vertices, the topology {}", bm->model.vertices, topo->mesh.n_vertices()));
    const Eigen::VectorXd w_exp =
        o.expression == "neutral" ? Eigen::VectorXd(bm->model.u_exp.row(bm->model.neutral_expression).transpose()) : f->fit_expression;
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_with_positions(topo->mesh, bm->model.face(f->fit_identity, w_exp));
    ctx.out(kMesh, std::move(out));
  }
};
FURROW_NODE(ReconstructBilinearNode);

}  // namespace furrow
