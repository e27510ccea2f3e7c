#include "nodes/stages/render/caption.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace furrow {

std::string fill_caption(const std::string& text, const std::function<const double*(const std::string&)>& lookup) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      out += c, ++i;
      continue;
    }
    if (c != '{') {
      out += c;
      continue;
    }
    const size_t close = text.find('}', i);
    if (close == std::string::npos) throw std::invalid_argument("caption '" + text + "': a '{' is not closed");
    const std::string field = text.substr(i + 1, close - i - 1);
    const size_t colon = field.find(':');
    const std::string name = field.substr(0, colon), spec = colon == std::string::npos ? "" : field.substr(colon);
    const double* v = lookup(name);
    if (!v) throw std::invalid_argument("caption '" + text + "': no value '" + name + "'");
    try {
      out += fmt::format(fmt::runtime("{" + spec + "}"), *v);
    } catch (const fmt::format_error& e) {
      throw std::invalid_argument("caption '" + text + "': '" + field + "': " + e.what());
    }
    i = close;
  }
  return out;
}

cv::Mat add_caption(const cv::Mat& bgr, const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  if (lines.empty()) return bgr.clone();
  // The text scaled to the image: about 28 characters across.
  const double scale = std::max(0.35, bgr.cols / 28.0 / 20.0);
  const int line_height = int(30 * scale) + 4;
  cv::Mat out(bgr.rows + line_height * int(lines.size()) + 6, bgr.cols, bgr.type(), cv::Scalar::all(255));
  bgr.copyTo(out(cv::Rect(0, 0, bgr.cols, bgr.rows)));
  for (size_t k = 0; k < lines.size(); ++k)
    cv::putText(out, lines[k], cv::Point(6, bgr.rows + line_height * int(k + 1)), cv::FONT_HERSHEY_SIMPLEX, scale,
                bgr.channels() == 1 ? cv::Scalar(40) : cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  return out;
}

}  // namespace furrow
