#include "nodes/stages/video/webm_transcode.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace fs = std::filesystem;

namespace furrow {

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

}  // namespace

bool transcode_to_webm(const fs::path& video, const fs::path& webm, std::string& why) {
  cv::VideoCapture in(video.string());
  if (!in.isOpened()) {
    why = fmt::format("{}: OpenCV cannot open it", video.string());
    return false;
  }
  double fps = in.get(cv::CAP_PROP_FPS);
  if (!(fps > 0 && fps < 1000)) fps = 25;
  fs::create_directories(webm.parent_path());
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

}  // namespace furrow
