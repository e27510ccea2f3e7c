// image.row and image.pair: pictures side by side (figure strips, per-frame comparisons).
#include <algorithm>
#include <stdexcept>

#include "graph/api/registry.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/render/render.h"
#include "nodes/values/image.h"

namespace furrow {

class ImageRowNode final : public Node {
  static constexpr In<Seq<Image>> kImages{"images"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return NodeSpec("image.row", "1", "Puts a sequence of images side by side (a figure strip).")
        .input(kImages, "the images, left to right")
        .holds_whole_sequence(kImages, "the strip is all of them side by side")
        .output(kImage, "the strip")
        .param_int("gap", 4, "white pixels between images", 0, 1000)
        .param_int("columns", 0, "wrap into rows of this many images (0: one row)", 0, 1000);
  }
  void compute(ComputeContext& ctx) const override {
    auto seq = ctx.in(kImages);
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
    ctx.out(kImage, image_from_mat(out));
  }
};
FURROW_NODE(ImageRowNode);

// Per-frame comparisons (coarse | wrinkled) for a video: run with
// foreach over both inputs.
class ImagePairNode final : public Node {
  static constexpr In<Image> kLeft{"left"};
  static constexpr In<Image> kRight{"right"};
  static constexpr OptionalIn<Image> kThird{"third"};
  static constexpr Out<Image> kImage{"image"};

 public:
  static NodeSpec describe() {
    return NodeSpec("image.pair", "1",
                    "Two or three images side by side (e.g. a coarse and a wrinkled render of one frame; with foreach "
                    "over both inputs, per frame).")
        .input(kLeft, "the left image")
        .input(kRight, "the right image")
        .input(kThird, "a third image, rightmost")
        .output(kImage, "the images side by side")
        .param_int("gap", 4, "white pixels between images", 0, 1000);
  }
  void compute(ComputeContext& ctx) const override {
    std::vector<cv::Mat> ims = {mat_from_image(*ctx.in(kLeft)), mat_from_image(*ctx.in(kRight))};
    if (ctx.has(kThird)) ims.push_back(mat_from_image(*ctx.in(kThird)));
    ctx.out(kImage, image_from_mat(hconcat_images(ims, int(ctx.params().get_int("gap")))));
  }
};
FURROW_NODE(ImagePairNode);

}  // namespace furrow
