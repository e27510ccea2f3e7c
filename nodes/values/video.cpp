#include "nodes/values/video.h"

#include <fmt/format.h>

#include <atomic>

#include "graph/api/registry.h"


namespace furrow {

void Video::hash(Hasher& h) const {
  h.add(int64_t(width)).add(int64_t(height)).add(int64_t(frames)).add(fps);
  h.add(std::string_view(avi));
}

void Video::serialize(BinaryWriter& w) const {
  w.i64(width);
  w.i64(height);
  w.i64(frames);
  w.f64(fps);
  w.str(avi);
}

std::vector<std::filesystem::path> Video::export_to(const std::filesystem::path& p) const {
  auto file = with_default_extension(p, ".avi");
  if (file.extension() != ".avi") throw std::runtime_error("a video exports as .avi, not '" + file.extension().string() + "'");
  write_file_atomic(file, avi);
  return {file};
}

std::string Video::summary() const {
  return fmt::format("video {}x{}, {} frames at {:g} fps ({} KB)", width, height, frames, fps, avi.size() / 1024);
}

namespace {
std::atomic<WebmTranscoder> g_transcoder{nullptr};
}  // namespace

void install_webm_transcoder(WebmTranscoder transcoder) { g_transcoder = transcoder; }

WebmTranscoder installed_webm_transcoder() { return g_transcoder.load(); }

static ValueTypeInfo video_info() {
  return {Video::kType, 1, "an encoded video (Motion-JPEG AVI), exported as .avi", [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto v = std::make_shared<Video>();
            v->width = int(r.i64()), v->height = int(r.i64()), v->frames = int(r.i64());
            v->fps = r.f64();
            v->avi = r.str();
            if (v->width < 0 || v->height < 0 || v->frames < 0 || !(v->fps > 0)) throw CorruptData("video header is invalid");
            return v;
          }};
}
FURROW_VALUE_TYPE(video_info);

}  // namespace furrow
