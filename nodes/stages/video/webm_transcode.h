#pragma once
// A video file re-encoded as VP8 WebM, which browsers play inline where
// they do not play the Motion-JPEG AVI Furrow exports (the run page's
// videos). Through OpenCV's FFmpeg backend; plain OpenCV, no engine
// dependency.
//
//   std::string why;
//   if (!transcode_to_webm("out/video.avi", "out/report/video.webm", why)) warn(why);
#include <filesystem>
#include <string>

namespace furrow {

// Writes `webm` beside itself and renames it when whole (a page never links
// half a video). Returns false, with `why` naming the file, when the video
// cannot be read or this OpenCV cannot write VP8.
bool transcode_to_webm(const std::filesystem::path& video, const std::filesystem::path& webm, std::string& why);

}  // namespace furrow
