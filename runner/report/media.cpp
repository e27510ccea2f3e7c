#include "runner/report/media.h"

#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <vector>

#include "base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace furrow::report {

namespace {

// OpenCV 4.6's FFmpeg writer prints "tag 'VP80' is not supported with codec
// id 139 and format 'webm'" on stderr, then writes VP8 WebM all the same: a
// false alarm on every run, so stderr is parked while the writer opens.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(2)) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    if (saved_ >= 0) ::dup2(saved_, 2), ::close(saved_);
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_;
};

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
  cv::Mat img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) throw std::runtime_error(fmt::format("{}: not an image OpenCV can read", image.string()));
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (img.cols > width) {
    const int h = std::max(1, int(double(img.rows) * width / img.cols + 0.5));
    cv::resize(img, img, cv::Size(width, h), 0, 0, cv::INTER_AREA);
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".jpg", img, buf, {cv::IMWRITE_JPEG_QUALITY, 85}))
    throw std::runtime_error(fmt::format("{}: JPEG encoding failed", thumb.string()));
  fs::create_directories(thumb.parent_path());
  write_file_atomic(thumb, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

bool write_webm(const fs::path& video, const fs::path& webm, std::string& why) {
  if (up_to_date(webm, video)) return true;
  cv::VideoCapture in(video.string());
  if (!in.isOpened()) {
    why = fmt::format("{}: OpenCV cannot open it", video.string());
    return false;
  }
  double fps = in.get(cv::CAP_PROP_FPS);
  if (!(fps > 0 && fps < 1000)) fps = 25;
  fs::create_directories(webm.parent_path());
  // Written beside, renamed when whole: a page never links half a video.
  const fs::path tmp = webm.string() + ".partial.webm";
  cv::VideoWriter out;
  cv::Mat frame;
  size_t frames = 0;
  while (in.read(frame)) {
    bool opened = out.isOpened();
    if (!opened) {
      QuietStderr quiet;
      opened = out.open(tmp.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('V', 'P', '8', '0'), fps, frame.size());
    }
    if (!opened) {
      why = fmt::format("{}: this OpenCV cannot write VP8 WebM", webm.string());
      return false;
    }
    out.write(frame);
    ++frames;
  }
  out.release();
  if (frames == 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    why = fmt::format("{}: no frames could be read", video.string());
    return false;
  }
  fs::rename(tmp, webm);
  return true;
}

}  // namespace furrow::report
