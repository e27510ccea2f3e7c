// image.caption: a line of text under a picture, filled from a frame's
// metrics (foreach: [image, metrics] gives each face its own numbers, e.g.
// Fig. 14's novelty scores).
#include <fmt/format.h>

#include "graph/registry.h"
#include "graph/types/metrics.h"
#include "nodes/render/caption.h"
#include "nodes/render/image_value_conversion.h"

namespace furrow {

class ImageCaptionNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("image.caption", "1",
                    "Writes a caption in a white strip under an image: the text, with {name} or {name:.2f} filled from "
                    "the metrics input ({{ and }} are braces; \\n starts a line).")
        .input("image", "image", "the picture")
        .input("metrics", "metrics", "the values the text names", true)
        .output("image", "image", "the picture with its caption")
        .param_string("text", "", "the caption, e.g. 'score {novelty_score:.1f}'");
  }
  void compute(ComputeContext& ctx) const override {
    std::shared_ptr<const Metrics> m = ctx.has_input("metrics") ? ctx.in<Metrics>("metrics") : nullptr;
    std::string text;
    try {
      text = fill_caption(ctx.params().get_string("text"), [&](const std::string& name) { return m ? m->find(name) : nullptr; });
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("param 'text': {}{}", e.what(), m ? "" : " (input 'metrics' is not connected)"));
    }
    ctx.out("image", image_from_mat(add_caption(mat_from_image(*ctx.in<Image>("image")), text)));
  }
};
FURROW_NODE(ImageCaptionNode);

}  // namespace furrow
