#include "runner/report/media.h"

#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "base/io/atomic_file.h"
#include "base/io/image_codec.h"
#include "nodes/adapters/builtin_module.h"

namespace fs = std::filesystem;

namespace furrow::report {

namespace {

bool up_to_date(const fs::path& made, const fs::path& from) {
  std::error_code ec;
  const auto a = fs::last_write_time(made, ec);
  if (ec) return false;
  const auto b = fs::last_write_time(from, ec);
  return !ec && a >= b;
}

}  // namespace

void write_thumbnail(const fs::path& image, const fs::path& thumb, int width) {
  if (up_to_date(thumb, image)) return;
  DecodedImage im = to_8bit_grey_or_bgr(read_image_file(image));
  cv::Mat img(im.height, im.width, im.channels == 1 ? CV_8UC1 : CV_8UC3, im.pixels.data());
  if (img.cols > width) {
    const int h = std::max(1, int(double(img.rows) * width / img.cols + 0.5));
    cv::Mat small;
    cv::resize(img, small, cv::Size(width, h), 0, 0, cv::INTER_AREA);
    img = small;
  }
  if (!img.isContinuous()) img = img.clone();
  const std::string jpg = encode_jpeg(img.data, img.cols, img.rows, img.channels(), 85);
  fs::create_directories(thumb.parent_path());
  write_file_atomic(thumb, jpg);
}

bool write_webm(const fs::path& video, const fs::path& webm, std::string& why) {
  if (up_to_date(webm, video)) return true;
  return transcode_video_to_webm(video, webm, why);
}

}  // namespace furrow::report
