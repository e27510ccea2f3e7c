#include "nodes/stages/video/video_encoding.h"

#include <fstream>
#include <optional>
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

std::string encode_mjpeg_avi(size_t count, const std::function<cv::Mat(size_t)>& frame_at, double fps,
                             const std::filesystem::path& scratch, int quality) {
  if (count == 0) throw std::invalid_argument("encode_mjpeg_avi: no frames");
  if (!(fps > 0)) throw std::invalid_argument("encode_mjpeg_avi: fps must be positive");
  std::filesystem::create_directories(scratch.parent_path());
  {
    std::optional<cv::VideoWriter> writer;
    cv::Size size;
    int channels = 0;
    cv::Mat bgr;
    for (size_t i = 0; i < count; ++i) {
      const cv::Mat f = frame_at(i);
      if (i == 0) size = f.size(), channels = f.channels();
      if (f.size() != size || f.channels() != channels || f.depth() != CV_8U || (channels != 1 && channels != 3))
        throw std::invalid_argument("encode_mjpeg_avi: frame " + std::to_string(i) + " is " + std::to_string(f.cols) + "x" +
                                    std::to_string(f.rows) + "x" + std::to_string(f.channels()) + ", frame 0 is " +
                                    std::to_string(size.width) + "x" + std::to_string(size.height) + "x" +
                                    std::to_string(channels) + " (8-bit)");
      if (!writer) writer = open_mjpeg_writer(scratch, fps, size, quality);
      if (f.channels() == 1) {
        cv::cvtColor(f, bgr, cv::COLOR_GRAY2BGR);
        writer->write(bgr);
      } else {
        writer->write(f);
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

std::string encode_mjpeg_avi(const std::vector<cv::Mat>& frames, double fps, const std::filesystem::path& scratch,
                             int quality) {
  return encode_mjpeg_avi(frames.size(), [&](size_t i) { return frames[i]; }, fps, scratch, quality);
}

}  // namespace furrow
