#pragma once
// An encoded video (a Motion-JPEG AVI: OpenCV writes and reads it without
// any codec library, so it plays and decodes everywhere Furrow builds).
// The node that makes it encodes once; the value keeps the file's bytes, so
// the cache and the export copy them unchanged. Exports as NAME.avi.
#include <filesystem>
#include <string>

#include "graph/value.h"

namespace furrow {

struct Video final : Value {
  int width = 0, height = 0, frames = 0;
  double fps = 30;
  std::string avi;  // the whole file

  std::string type_name() const override { return "video"; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + avi.size(); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// A video file re-encoded as VP8 WebM, for browsers (the run page): the
// video module's work (nodes/video/webm_transcode.h), loaded by the first
// call, so that only a run with videos loads OpenCV's video I/O. false, with
// `why`, when the video cannot be read or VP8 cannot be written.
bool transcode_video_to_webm(const std::filesystem::path& video, const std::filesystem::path& webm, std::string& why);

// The video module installs its transcoder when it loads.
using WebmTranscoder = bool (*)(const std::filesystem::path&, const std::filesystem::path&, std::string&);
void install_webm_transcoder(WebmTranscoder transcoder);

}  // namespace furrow
