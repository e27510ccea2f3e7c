// capture.frame_mesh and capture.thumbnail (capture.synthesize and
// capture.ingest, which need video I/O, are in capture_video_nodes.cpp).
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/image.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

struct FrameMeshOptions {
  std::string which = "coarse";
};

const ParamBinding<FrameMeshOptions>& frame_mesh_params() {
  static const auto b = ParamBinding<FrameMeshOptions>().choice("which", &FrameMeshOptions::which, {"coarse", "detailed"},
                                                                "the coarse face, or coarse + wrinkles");
  return b;
}

}  // namespace

class FrameMeshNode final : public Node {
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr In<Mesh> kTopology{"topology"};
  static constexpr Out<Mesh> kMesh{"mesh"};

 public:
  static NodeSpec describe() {
    return frame_mesh_params().declare(
        NodeSpec("capture.frame_mesh", "1",
                 "A frame's coarse face as a mesh on the capture topology, with its per-vertex 'displacement'; "
                 "or the detailed face (coarse moved along its normals).")
            .input(kFrame, "the frame")
            .input(kTopology, "the capture's topology")
            .output(kMesh, "the face"));
  }
  void compute(ComputeContext& ctx) const override {
    const FrameMeshOptions o = frame_mesh_params().read(ctx.params());
    auto f = ctx.in(kFrame);
    auto topo = ctx.in(kTopology);
    if (f->frame.coarse.size() == 0) throw std::runtime_error("frame " + std::to_string(f->frame.source_frame) + " has no geometry");
    if (size_t(f->frame.coarse.rows()) != topo->mesh.n_vertices())
      throw std::runtime_error(fmt::format("frame {}: {} vertices, the topology has {}", f->frame.source_frame,
                                           f->frame.coarse.rows(), topo->mesh.n_vertices()));
    const std::string which = o.which;
    auto out = std::make_shared<Mesh>();
    Eigen::MatrixX3d p = f->frame.coarse;
    if (which == "detailed" && f->frame.displacement.size()) p = displace_along_normals(topo->mesh, p, f->frame.displacement);
    out->mesh = mesh_with_positions(topo->mesh, p);
    if (f->frame.displacement.size()) {
      auto h = out->add_scalar_property("displacement");
      for (auto v : out->mesh.vertices()) out->mesh.property(h, v) = f->frame.displacement[v.idx()];
    }
    ctx.out(kMesh, std::move(out));
  }
};
FURROW_NODE(FrameMeshNode);

class FrameThumbnailNode final : public Node {
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return NodeSpec("capture.thumbnail", "1", "A frame's video thumbnail as an image.")
        .input(kFrame, "the frame")
        .output(kImage, "the thumbnail");
  }
  void compute(ComputeContext& ctx) const override {
    auto f = ctx.in(kFrame);
    if (f->frame.thumbnail.empty()) throw std::runtime_error("frame " + std::to_string(f->frame.source_frame) + " has no thumbnail");
    ctx.out(kImage, image_from_mat(f->frame.thumbnail));
  }
};
FURROW_NODE(FrameThumbnailNode);

}  // namespace furrow
