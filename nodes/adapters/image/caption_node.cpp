// image.caption: a line of text under a picture, filled from a frame's
// metrics (foreach: [image, metrics] gives each face its own numbers, e.g.
// Fig. 14's novelty scores).
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/render/caption.h"

namespace furrow {

namespace {

struct ImageCaptionOptions {
  std::string text = "";
};

const ParamBinding<ImageCaptionOptions>& image_caption_params() {
  static const auto b =
      ParamBinding<ImageCaptionOptions>().add("text", &ImageCaptionOptions::text, "the caption, e.g. 'score {novelty_score:.1f}'");
  return b;
}

}  // namespace

class ImageCaptionNode final : public Node {
  static constexpr In<Image> kImage{"image"};
  static constexpr OptionalIn<Metrics> kMetrics{"metrics"};
  static constexpr Out<Image> kImageOut{"image"};

 public:
  static NodeSpec describe() {
    return image_caption_params().declare(
        NodeSpec("image.caption", "1",
                 "Writes a caption in a white strip under an image: the text, with {name} or {name:.2f} filled from "
                 "the metrics input ({{ and }} are braces; \\n starts a line).")
            .input(kImage, "the picture")
            .input(kMetrics, "the values the text names")
            .output(kImageOut, "the picture with its caption"));
  }
  void compute(ComputeContext& ctx) const override {
    const ImageCaptionOptions o = image_caption_params().read(ctx.params());
    std::shared_ptr<const Metrics> m = ctx.has(kMetrics) ? ctx.in(kMetrics) : nullptr;
    std::string text;
    try {
      text = fill_caption(o.text, [&](const std::string& name) { return m ? m->find(name) : nullptr; });
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("param 'text': {}{}", e.what(), m ? "" : " (input 'metrics' is not connected)"));
    }
    ctx.out(kImageOut, image_from_mat(add_caption(mat_from_image(*ctx.in(kImage)), text)));
  }
};
FURROW_NODE(ImageCaptionNode);

}  // namespace furrow
