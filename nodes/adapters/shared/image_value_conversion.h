#pragma once
// cv::Mat <-> the engine's Image value (8-bit grey or BGR).
#include <opencv2/core.hpp>
#include <stdexcept>

#include "nodes/values/image.h"

namespace furrow {

inline std::shared_ptr<Image> image_from_mat(const cv::Mat& m) {
  if (m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3))
    throw std::invalid_argument("image_from_mat: needs an 8-bit grey or BGR image");
  auto im = std::make_shared<Image>(m.rows, m.cols, m.channels());
  cv::Mat dst(m.rows, m.cols, m.type(), im->pixels.data());
  m.copyTo(dst);
  return im;
}

inline cv::Mat mat_from_image(const Image& im) {
  cv::Mat view(im.height, im.width, im.channels == 1 ? CV_8UC1 : CV_8UC3, const_cast<uint8_t*>(im.pixels.data()));
  return view.clone();
}

}  // namespace furrow
