#pragma once
// An encoded video (a Motion-JPEG AVI: OpenCV writes and reads it without
// any codec library, so it plays and decodes everywhere Furrow builds).
// The node that makes it encodes once; the value keeps the file's bytes, so
// the cache and the export copy them unchanged. Exports as NAME.avi.
#include <filesystem>
#include <string>

#include "graph/api/value.h"

namespace furrow {

struct Video final : Value {
  int width = 0, height = 0, frames = 0;
  double fps = 30;
  std::string avi;  // the whole file

  static constexpr const char* kType = "video";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + avi.size(); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// The video module installs its WebM transcoder when it loads (the run page's
// re-encoding, nodes/stages/video/webm_transcode.h); transcode_video_to_webm
// (nodes/adapters/builtin_module.h) loads the module and calls it.
using WebmTranscoder = bool (*)(const std::filesystem::path&, const std::filesystem::path&, std::string&);
void install_webm_transcoder(WebmTranscoder transcoder);
WebmTranscoder installed_webm_transcoder();  // null until the video module loads

}  // namespace furrow
