// mesh.displace: a per-vertex displacement applied along the normals.
// The worked example of docs/writing-nodes.md: ports as typed handles, params
// bound to an options struct, the math a stage function.
#include <string>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {
namespace {

struct DisplaceOptions {
  std::string property = "displacement";
  double scale = 1;
};

const ParamBinding<DisplaceOptions>& displace_params() {
  static const auto b = ParamBinding<DisplaceOptions>()
                            .add("property", &DisplaceOptions::property, "the scalar property, in the mesh's units")
                            .add("scale", &DisplaceOptions::scale, "multiplies the displacement", -1e6, 1e6);
  return b;
}

}  // namespace

class DisplaceMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr Out<Mesh> kDisplaced{"mesh"};

 public:
  static NodeSpec describe() {
    return displace_params().declare(
        NodeSpec("mesh.displace", "1",
                 "Moves every vertex along its (area-weighted) normal by a per-vertex scalar property times a "
                 "scale: wrinkle displacement on a coarse face gives the detailed face.")
            .input(kMesh, "the coarse mesh with the property")
            .output(kDisplaced, "the displaced mesh (properties kept)"));
  }
  void compute(ComputeContext& ctx) const override {
    const DisplaceOptions o = displace_params().read(ctx.params());
    const auto in = ctx.in(kMesh);  // std::shared_ptr<const Mesh>, never null: the input is required
    const Eigen::VectorXd d = o.scale * scalar_property(*in, o.property);
    auto out = std::make_shared<Mesh>(*in);
    set_mesh_positions(out->mesh, displace_along_normals(in->mesh, positions_of(in->mesh), d));
    ctx.out(kDisplaced, std::move(out));  // an output of another type would not compile
  }
};
FURROW_NODE(DisplaceMeshNode);

}  // namespace furrow
