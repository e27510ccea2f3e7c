// render.mesh and image.row: the CPU renderer as nodes.
#include <fmt/format.h>

#include "graph/param_binding.h"
#include "graph/registry.h"
#include "graph/types/matrix.h"
#include "nodes/values/float_map.h"
#include "nodes/values/image.h"
#include "nodes/values/mesh.h"
#include "graph/types/sequence.h"
#include "nodes/render/image_value_conversion.h"
#include "nodes/render/picture_settings.h"
#include "nodes/render/render.h"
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
 public:
  static NodeSpec describe() {
    return picture_params().declare(
        NodeSpec("render.mesh", "2",
                 "Renders a mesh to an image (z-buffer, smooth shading; clay like the paper's figures, or skin), "
                 "optionally colour-mapping one of its per-vertex scalar properties, and optionally with a UV "
                 "displacement map applied per pixel (bump mapping: a coarse mesh shows the map's furrows at the "
                 "map's resolution).")
            .input("mesh", "mesh", "the mesh")
            .input("map", "float_map", "a displacement map over the mesh's UVs (channel 0, the mesh's units along the normal)", true)
            .input("frame_on", "mesh", "frame the camera on this mesh instead (a neutral: one camera for every frame of an animation)", true)
            .input("facing", "matrix",
                   "the face's frame in the mesh's coordinates (face.facing's: columns right, up, front): `view` is "
                   "taken in it, so a mesh written z-up or facing -z is seen from its face's front, upright (without: "
                   "front is +z, up +y)", true)
            .output("image", "image", "the picture"));
  }
  void compute(ComputeContext& ctx) const override {
    auto mesh = ctx.in<Mesh>("mesh");
    const PictureSettings s = picture_params().read(ctx.params());
    const auto framed = ctx.has_input("frame_on") ? ctx.in<Mesh>("frame_on") : mesh;
    Eigen::Matrix3d facing = Eigen::Matrix3d::Identity();
    if (ctx.has_input("facing")) {
      const Eigen::MatrixXd& f = ctx.in<Matrix>("facing")->value;
      if (f.rows() != 3 || f.cols() != 3 || !(f.transpose() * f).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || f.determinant() < 0)
        throw std::invalid_argument(fmt::format("input 'facing' is a {}x{} matrix, not a rotation (face.facing's)", f.rows(), f.cols()));
      facing = f;
    }
    RenderOptions o = picture_options(s, framed->mesh, facing);
    std::shared_ptr<const FloatMap> map;
    std::vector<float> channel0;  // only for a map of several channels
    if (ctx.has_input("map")) {
      map = ctx.in<FloatMap>("map");
      if (map->channels != 1) channel0 = first_channel(*map);
      o.bump = BumpMap{map->channels != 1 ? channel0.data() : map->data.data(), map->height, map->width, s.map_scale};
    }
    Eigen::VectorXd scalar;
    if (!s.property.empty()) {
      scalar = scalar_property(*mesh, s.property);
      o.scalar = &scalar;
    }
    ctx.out("image", image_from_mat(render_mesh(mesh->mesh, o)));
  }
};
FURROW_NODE(RenderMeshNode);

class ImageRowNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("image.row", "1", "Puts a sequence of images side by side (a figure strip).")
        .input("images", "seq<image>", "the images, left to right")
        .holds_whole_sequence("images", "the strip is all of them side by side")
        .output("image", "image", "the strip")
        .param_int("gap", 4, "white pixels between images", 0, 1000)
        .param_int("columns", 0, "wrap into rows of this many images (0: one row)", 0, 1000);
  }
  void compute(ComputeContext& ctx) const override {
    auto seq = ctx.in<Sequence>("images");
    if (seq->size() == 0) throw std::runtime_error("the sequence is empty");
    const int gap = int(ctx.params().get_int("gap"));
    int cols = int(ctx.params().get_int("columns"));
    if (cols <= 0) cols = int(seq->size());
    std::vector<cv::Mat> rows;
    for (size_t start = 0; start < seq->size(); start += size_t(cols)) {
      std::vector<cv::Mat> ims;
      for (size_t i = start; i < std::min(seq->size(), start + size_t(cols)); ++i) ims.push_back(mat_from_image(*seq->item<Image>(i)));
      rows.push_back(hconcat_images(ims, gap));
    }
    int width = 0;
    for (auto& r : rows) width = std::max(width, r.cols);
    cv::Mat out(0, width, CV_8UC3);
    for (auto& r : rows) {
      cv::Mat padded(r.rows + (out.rows ? gap : 0), width, CV_8UC3, cv::Scalar(255, 255, 255));
      r.copyTo(padded(cv::Rect(0, out.rows ? gap : 0, r.cols, r.rows)));
      out.push_back(padded);
    }
    ctx.out("image", image_from_mat(out));
  }
};
FURROW_NODE(ImageRowNode);

// Per-frame comparisons (coarse | wrinkled) for a video: run with
// foreach over both inputs.
class ImagePairNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("image.pair", "1",
                    "Two or three images side by side (e.g. a coarse and a wrinkled render of one frame; with foreach "
                    "over both inputs, per frame).")
        .input("left", "image", "the left image")
        .input("right", "image", "the right image")
        .input("third", "image", "a third image, rightmost", true)
        .output("image", "image", "the images side by side")
        .param_int("gap", 4, "white pixels between images", 0, 1000);
  }
  void compute(ComputeContext& ctx) const override {
    std::vector<cv::Mat> ims = {mat_from_image(*ctx.in<Image>("left")), mat_from_image(*ctx.in<Image>("right"))};
    if (ctx.has_input("third")) ims.push_back(mat_from_image(*ctx.in<Image>("third")));
    ctx.out("image", image_from_mat(hconcat_images(ims, int(ctx.params().get_int("gap")))));
  }
};
FURROW_NODE(ImagePairNode);

}  // namespace furrow
