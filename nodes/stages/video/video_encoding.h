#pragma once
// Frames -> a Motion-JPEG AVI (plays everywhere; OpenCV reads it back
// without any codec library). Written through OpenCV's FFmpeg backend where
// it has one: OpenCV 4.6's built-in MJPEG encoder truncates some frames
// (libjpeg: "premature end of data segment"; 20 of 720 capture frames at
// 160×200). The built-in one is the fallback. Either gives the same bytes
// for the same frames on one installation.
//
//   std::string avi = encode_mjpeg_avi(frames, 30.0, work / "video.avi");
//   std::string avi = encode_mjpeg_avi(n, [&](size_t i) { return render(i); }, 30.0, work / "video.avi");
//   cv::VideoWriter w = open_mjpeg_writer(file, 30.0, {160, 200});  // streaming
//
// The writer needs a file, so `scratch` is written and removed. Plain
// OpenCV; no engine dependency.
#include <filesystem>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace furrow {

// Throws std::invalid_argument for no frames, fps <= 0, or a frame whose
// size or channel count differs from frame 0's (naming it); std::runtime_error
// if OpenCV cannot write.
// A Motion-JPEG AVI writer on `file` (FFmpeg backend, else OpenCV's own,
// which alone takes `quality`); throws std::runtime_error if neither opens.
cv::VideoWriter open_mjpeg_writer(const std::filesystem::path& file, double fps, cv::Size size, int quality = 90);

std::string encode_mjpeg_avi(const std::vector<cv::Mat>& frames, double fps, const std::filesystem::path& scratch,
                             int quality = 90);
// The same from frames asked for one at a time, in order (a long sequence
// is never held): frame_at(i) for i < count. A bad frame is an error when it
// is reached, with the scratch file removed by the next encode.
std::string encode_mjpeg_avi(size_t count, const std::function<cv::Mat(size_t)>& frame_at, double fps,
                             const std::filesystem::path& scratch, int quality = 90);

}  // namespace furrow
