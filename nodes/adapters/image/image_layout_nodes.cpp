// image.row and image.pair: pictures side by side (figure strips, per-frame comparisons).
#include <algorithm>
#include <stdexcept>

#include "graph/api/param_binding.h"
#include "graph/api/picture_makers.h"
#include "graph/api/registry.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/render/render.h"
#include "nodes/values/image.h"

namespace furrow {

namespace {

struct ImageRowOptions {
  int64_t gap = 4;
  int64_t columns = 0;
};

const ParamBinding<ImageRowOptions>& image_row_params() {
  static const auto b = ParamBinding<ImageRowOptions>()
                            .add("gap", &ImageRowOptions::gap, "white pixels between images", 0, 1000)
                            .add("columns", &ImageRowOptions::columns, "wrap into rows of this many images (0: one row)", 0, 1000);
  return b;
}

}  // namespace

class ImageRowNode final : public Node {
  static constexpr In<Seq<Image>> kImages{"images"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return image_row_params().declare(NodeSpec("image.row", "1", "Puts a sequence of images side by side (a figure strip).")
                                          .input(kImages, "the images, left to right")
                                          .holds_whole_sequence(kImages, "the strip is all of them side by side")
                                          .output(kImage, "the strip"));
  }
  void compute(ComputeContext& ctx) const override {
    const ImageRowOptions o = image_row_params().read(ctx.params());
    auto seq = ctx.in(kImages);
    if (seq->size() == 0) throw std::runtime_error("the sequence is empty");
    const int gap = int(o.gap);
    int cols = int(o.columns);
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
    ctx.out(kImage, image_from_mat(out));
  }
};
FURROW_NODE(ImageRowNode);
// An output's `picture:` of a sequence of images: one row (or grid) of them.
FURROW_PICTURE_MAKER(Image::kType, "image.row", true);

namespace {

struct ImagePairOptions {
  int64_t gap = 4;
};

const ParamBinding<ImagePairOptions>& image_pair_params() {
  static const auto b = ParamBinding<ImagePairOptions>().add("gap", &ImagePairOptions::gap, "white pixels between images", 0, 1000);
  return b;
}

}  // namespace

// Per-frame comparisons (coarse | wrinkled) for a video: run with
// foreach over both inputs.
class ImagePairNode final : public Node {
  static constexpr In<Image> kLeft{"left"};
  static constexpr In<Image> kRight{"right"};
  static constexpr OptionalIn<Image> kThird{"third"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return image_pair_params().declare(
        NodeSpec("image.pair", "1",
                 "Two or three images side by side (e.g. a coarse and a wrinkled render of one frame; with foreach "
                 "over both inputs, per frame).")
            .input(kLeft, "the left image")
            .input(kRight, "the right image")
            .input(kThird, "a third image, rightmost")
            .output(kImage, "the images side by side"));
  }
  void compute(ComputeContext& ctx) const override {
    const ImagePairOptions o = image_pair_params().read(ctx.params());
    std::vector<cv::Mat> ims = {mat_from_image(*ctx.in(kLeft)), mat_from_image(*ctx.in(kRight))};
    if (ctx.has(kThird)) ims.push_back(mat_from_image(*ctx.in(kThird)));
    ctx.out(kImage, image_from_mat(hconcat_images(ims, int(o.gap))));
  }
};
FURROW_NODE(ImagePairNode);

}  // namespace furrow
