#include "nodes/render/video_encoding.h"

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <stdexcept>

namespace furrow {

cv::VideoWriter open_mjpeg_writer(const std::filesystem::path& file, double fps, cv::Size size, int quality) {
  const int mjpg = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  cv::VideoWriter writer;
  // FFmpeg's writer takes no quality parameter through OpenCV (it refuses
  // to open with one); it has its own rate control.
  if (writer.open(file.string(), cv::CAP_FFMPEG, mjpg, fps, size)) return writer;
  if (writer.open(file.string(), cv::CAP_OPENCV_MJPEG, mjpg, fps, size, {cv::VIDEOWRITER_PROP_QUALITY, quality})) return writer;
  throw std::runtime_error(file.string() + ": OpenCV cannot write a Motion-JPEG AVI here");
}

std::string encode_mjpeg_avi(const std::vector<cv::Mat>& frames, double fps, const std::filesystem::path& scratch,
                             int quality) {
  if (frames.empty()) throw std::invalid_argument("encode_mjpeg_avi: no frames");
  if (!(fps > 0)) throw std::invalid_argument("encode_mjpeg_avi: fps must be positive");
  const cv::Size size = frames[0].size();
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].size() != size || frames[i].channels() != frames[0].channels() || frames[i].depth() != CV_8U)
      throw std::invalid_argument("encode_mjpeg_avi: frame " + std::to_string(i) + " is " + std::to_string(frames[i].cols) +
                                  "x" + std::to_string(frames[i].rows) + "x" + std::to_string(frames[i].channels()) +
                                  ", frame 0 is " + std::to_string(size.width) + "x" + std::to_string(size.height) + "x" +
                                  std::to_string(frames[0].channels()) + " (8-bit)");
  }
  std::filesystem::create_directories(scratch.parent_path());
  {
    cv::VideoWriter writer = open_mjpeg_writer(scratch, fps, size, quality);
    cv::Mat bgr;
    for (const cv::Mat& f : frames) {
      if (f.channels() == 1) {
        cv::cvtColor(f, bgr, cv::COLOR_GRAY2BGR);
        writer.write(bgr);
      } else {
        writer.write(f);
      }
    }
  }
  std::ifstream in(scratch, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  in.close();
  std::filesystem::remove(scratch);
  return bytes.str();
}

}  // namespace furrow
