#pragma once
// Frames -> a Motion-JPEG AVI, through OpenCV's own MJPEG writer (no codec
// library: the file is the same on every machine for the same frames).
//
//   std::string avi = encode_mjpeg_avi(frames, 30.0, work / "video.avi");
//
// The writer needs a file, so `scratch` is written and removed. Plain
// OpenCV; no engine dependency.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace furrow {

// Throws std::invalid_argument for no frames, fps <= 0, or a frame whose
// size or channel count differs from frame 0's (naming it); std::runtime_error
// if OpenCV cannot write.
std::string encode_mjpeg_avi(const std::vector<cv::Mat>& frames, double fps, const std::filesystem::path& scratch,
                             int quality = 90);

}  // namespace furrow
