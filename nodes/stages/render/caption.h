#pragma once
// Captions under pictures (a figure's per-face numbers, Fig. 14's scores):
// a text with {name} or {name:.2f} placeholders filled from named values,
// and the text drawn in a white strip under an image.
//
//   std::string t = fill_caption("score {novelty_score:.1f}", lookup);  // "score 3.4"
//   cv::Mat with_caption = add_caption(bgr, t);
//
// OpenCV core and imgproc only; no engine dependency.
#include <functional>
#include <opencv2/core.hpp>
#include <string>

namespace furrow {

// `lookup` returns the value of a name, or nullptr. Throws
// std::invalid_argument for an unknown name (saying which), an unclosed
// brace or a format spec fmt rejects. "{{" and "}}" are literal braces.
std::string fill_caption(const std::string& text, const std::function<const double*(const std::string&)>& lookup);

// The image with a white strip below it holding `text` (one line per '\n'),
// sized to the image's width.
cv::Mat add_caption(const cv::Mat& bgr, const std::string& text);

}  // namespace furrow
