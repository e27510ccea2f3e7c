// render.mesh: the CPU renderer as a node.
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/picture_makers.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/render/picture_settings.h"
#include "nodes/stages/render/render.h"
#include "nodes/values/float_map.h"
#include "nodes/values/image.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {
namespace {

const ParamBinding<PictureSettings>& picture_params() {
  using S = PictureSettings;
  static const auto b =
      ParamBinding<S>()
          .add("width", &S::width, "image width", 16, 8192)
          .add("height", &S::height, "image height", 16, 8192)
          .choice("material", &S::material, {"clay", "skin"},
                  "clay: neutral grey under a raking key light (the paper's figures); skin: warm, one light")
          .add("map_scale", &S::map_scale, "multiplies the displacement map's values", -1e6, 1e6)
          .choice("view", &S::view, {"front", "left", "right", "three_quarter", "top"}, "camera direction")
          .add("fov", &S::fov, "vertical field of view in degrees (0: orthographic)", 0, 120)
          .add("zoom", &S::zoom, "magnification about the mesh's centre", 0.1, 100)
          .add("property", &S::property, "per-vertex scalar property to colour-map ('' for plain skin)")
          .choice("color_map", &S::color_map, {"diverging", "sequential"}, "colour map of the property")
          .add("range", &S::range, "colour range ±range (diverging) or 0..range (sequential); 0 = automatic", 0, 1e12);
  return b;
}

// Channel 0 of a map, row-major (the bump map reads one channel).
std::vector<float> first_channel(const FloatMap& map) {
  std::vector<float> c(size_t(map.height) * size_t(map.width));
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) c[size_t(y) * size_t(map.width) + size_t(x)] = map.at(y, x);
  return c;
}

}  // namespace

class RenderMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr OptionalIn<FloatMap> kMap{"map"};
  static constexpr OptionalIn<Mesh> kFrameOn{"frame_on"};
  static constexpr OptionalIn<Matrix> kFacing{"facing"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return picture_params().declare(
        NodeSpec("render.mesh", "2",
                 "Renders a mesh to an image (z-buffer, smooth shading; clay like the paper's figures, or skin), "
                 "optionally colour-mapping one of its per-vertex scalar properties, and optionally with a UV "
                 "displacement map applied per pixel (bump mapping: a coarse mesh shows the map's furrows at the "
                 "map's resolution).")
            .input(kMesh, "the mesh")
            .input(kMap, "a displacement map over the mesh's UVs (channel 0, the mesh's units along the normal)")
            .input(kFrameOn, "frame the camera on this mesh instead (a neutral: one camera for every frame of an animation)")
            .input(kFacing,
                   "the face's frame in the mesh's coordinates (face.facing's: columns right, up, front): `view` is "
                   "taken in it, so a mesh written z-up or facing -z is seen from its face's front, upright (without: "
                   "front is +z, up +y)")
            .output(kImage, "the picture"));
  }
  void compute(ComputeContext& ctx) const override {
    auto mesh = ctx.in(kMesh);
    const PictureSettings s = picture_params().read(ctx.params());
    const auto framed = ctx.has(kFrameOn) ? ctx.in(kFrameOn) : mesh;
    Eigen::Matrix3d facing = Eigen::Matrix3d::Identity();
    if (ctx.has(kFacing)) {
      const Eigen::MatrixXd& f = ctx.in(kFacing)->value;
      if (f.rows() != 3 || f.cols() != 3 || !(f.transpose() * f).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || f.determinant() < 0)
        throw std::invalid_argument(fmt::format("input 'facing' is a {}x{} matrix, not a rotation (face.facing's)", f.rows(), f.cols()));
      facing = f;
    }
    RenderOptions o = picture_options(s, framed->mesh, facing);
    std::shared_ptr<const FloatMap> map;
    std::vector<float> channel0;  // only for a map of several channels
    if (ctx.has(kMap)) {
      map = ctx.in(kMap);
      if (map->channels != 1) channel0 = first_channel(*map);
      o.bump = BumpMap{map->channels != 1 ? channel0.data() : map->data.data(), map->height, map->width, s.map_scale};
    }
    Eigen::VectorXd scalar;
    if (!s.property.empty()) {
      scalar = scalar_property(*mesh, s.property);
      o.scalar = &scalar;
    }
    ctx.out(kImage, image_from_mat(render_mesh(mesh->mesh, o)));
  }
};
FURROW_NODE(RenderMeshNode);
// An output's `picture:` of a mesh (or, per frame, of a sequence of them).
FURROW_PICTURE_MAKER(Mesh::kType, "render.mesh", false);

}  // namespace furrow
