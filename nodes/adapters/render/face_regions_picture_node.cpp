// render.face_regions: where the named face regions lie on a mesh (the
// regions that wrinkle_gain scales, face_regions.h), each in its own colour
// with its soft border blending into grey, and a legend beside the face; the
// run page shows it with the other pictures.
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/face_model/face_regions.h"
#include "nodes/stages/render/picture_settings.h"
#include "nodes/stages/render/render.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"

namespace furrow {
namespace {

// One colour per region, in region_names() order (RGB); mirrored regions
// share a hue, the subject's left lighter.
const std::vector<Eigen::Vector3d>& region_palette() {
  static const std::vector<Eigen::Vector3d> p = {
      {0.89, 0.33, 0.29}, {0.96, 0.76, 0.19}, {0.40, 0.70, 0.97}, {0.18, 0.44, 0.83}, {0.62, 0.87, 0.55}, {0.30, 0.66, 0.33},
      {0.88, 0.50, 0.90}, {0.58, 0.28, 0.72}, {0.99, 0.63, 0.46}, {0.80, 0.45, 0.25}, {0.45, 0.82, 0.84}};
  return p;
}
const Eigen::Vector3d kNoRegion{0.82, 0.82, 0.82};

// The weights as colours: a region's core in its colour, its band blending
// to grey, overlapping bands mixed.
Eigen::MatrixX3d region_colors(const FaceRegions& r) {
  if (region_palette().size() != size_t(r.weights.cols()))
    throw std::logic_error(fmt::format("render.face_regions: {} colours for {} regions", region_palette().size(), r.weights.cols()));
  Eigen::MatrixX3d c(r.weights.rows(), 3);
  for (Eigen::Index v = 0; v < r.weights.rows(); ++v) {
    const double total = r.weights.row(v).sum();
    Eigen::Vector3d mixed = kNoRegion * (1 - std::min(total, 1.0));
    for (Eigen::Index k = 0; k < r.weights.cols(); ++k) mixed += r.weights(v, k) / std::max(total, 1.0) * region_palette()[size_t(k)];
    c.row(v) = mixed.transpose();
  }
  return c;
}

// A column of swatches and names, `height` pixels high (BGR).
cv::Mat legend(const std::vector<std::string>& names, int height, double border_iod) {
  const int row = std::max(18, std::min(48, height / int(names.size() + 3)));
  const double font = row / 40.0;
  int text_width = 0, baseline = 0;
  for (const std::string& n : names) text_width = std::max(text_width, cv::getTextSize(n, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline).width);
  const int width = 24 + row * 2 / 3 + text_width;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int top = std::max(0, (height - row * int(names.size() + 2)) / 2);
  for (size_t k = 0; k < names.size(); ++k) {
    const Eigen::Vector3d& c = region_palette()[k];
    const int y = top + row * int(k);
    cv::rectangle(img, cv::Rect(8, y + row / 6, row * 2 / 3, row * 2 / 3), cv::Scalar(255 * c.z(), 255 * c.y(), 255 * c.x()), cv::FILLED);
    cv::putText(img, names[k], cv::Point(16 + row * 2 / 3, y + row * 3 / 4), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(40, 40, 40), 1,
                cv::LINE_AA);
  }
  cv::putText(img, fmt::format("borders {:.2f} IOD", border_iod), cv::Point(8, top + row * int(names.size() + 1)),
              cv::FONT_HERSHEY_SIMPLEX, font * 0.8, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  return img;
}

}  // namespace

namespace {

struct FaceRegionsPictureOptions {
  int64_t width = 820;
  int64_t height = 1024;
};

const ParamBinding<FaceRegionsPictureOptions>& face_regions_picture_params() {
  static const auto b = ParamBinding<FaceRegionsPictureOptions>()
                            .add("width", &FaceRegionsPictureOptions::width, "the face's picture width", 16, 8192)
                            .add("height", &FaceRegionsPictureOptions::height, "the picture height", 16, 8192);
  return b;
}

}  // namespace

class FaceRegionsPictureNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return face_regions_picture_params().declare(
        NodeSpec("render.face_regions", "1",
                 "Draws the named face regions that region gains scale (forehead, glabella, crows_feet_L/R, "
                 "under_eye_L/R, nasolabial_L/R, cheek_L/R, chin) on a mesh, placed from its model's 68 landmarks: "
                 "each core in its colour, the soft border blending to grey, with a legend beside the face.")
            .input(kMesh, "the face (the model's topology, or a subdivision of it: the landmarks index its first vertices)")
            .input(kModel, "its model: the 68 landmarks")
            .output(kImage, "the face and the legend"));
  }
  void compute(ComputeContext& ctx) const override {
    const FaceRegionsPictureOptions opts = face_regions_picture_params().read(ctx.params());
    auto mesh = ctx.in(kMesh);
    const FaceModel& fm = ctx.in(kModel)->model;
    FaceRegions regions;
    try {
      regions = face_regions(positions_of(mesh->mesh), fm.landmarks);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("input 'model': {}", e.what()));
    }
    const Eigen::MatrixX3d colors = region_colors(regions);
    PictureSettings s;  // framed as render.mesh frames it: front, clay
    s.width = int(opts.width);
    s.height = int(opts.height);
    RenderOptions o = picture_options(s, mesh->mesh);
    o.vertex_rgb = &colors;
    const cv::Mat face = render_mesh(mesh->mesh, o);
    ctx.out(kImage, image_from_mat(hconcat_images({face, legend(regions.names, o.height, regions.border)}, 0)));
  }
};
FURROW_NODE(FaceRegionsPictureNode);

}  // namespace furrow
