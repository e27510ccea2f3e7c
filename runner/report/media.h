#pragma once
// Pictures and videos for the run page: small JPEG thumbnails (the page
// shows those and links the full file, so a 1,000-frame run stays light),
// and videos re-encoded as WebM (VP8), which browsers play inline where
// they do not play the AVI files Furrow exports.
#include <filesystem>
#include <string>

namespace furrow::report {

// Writes `thumb` (JPEG, at most `width` pixels wide, never enlarged) from an
// image file (8- or 16-bit PNG, JPEG); kept when newer than the source.
// Throws std::runtime_error naming the file when it cannot be read.
void write_thumbnail(const std::filesystem::path& image, const std::filesystem::path& thumb, int width);

// Re-encodes `video` as `webm`, kept when newer than the source; returns
// false (with `why`) when this OpenCV cannot read the video or write VP8.
bool write_webm(const std::filesystem::path& video, const std::filesystem::path& webm, std::string& why);

}  // namespace furrow::report
