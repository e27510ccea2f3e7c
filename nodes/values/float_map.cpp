#include "nodes/values/float_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

#include "base/io/image_codec.h"
#include "base/io/npy.h"
#include "nodes/values/exr_file.h"
#include "graph/api/registry.h"

namespace furrow {

void FloatMap::hash(Hasher& h) const {
  h.add(int64_t(height)).add(int64_t(width)).add(int64_t(channels));
  // Float bit patterns are hashed directly: maps are large and bit-exact
  // equality is what the cache needs.
  h.add(uint64_t(data.size())).add_bytes(data.data(), data.size() * sizeof(float));
  h.add(uint64_t(mask.size())).add_bytes(mask.data(), mask.size());
}

void FloatMap::serialize(BinaryWriter& w) const {
  w.i64(height);
  w.i64(width);
  w.i64(channels);
  w.pod_vector(data);
  w.pod_vector(mask);
}

std::string FloatMap::summary() const { return fmt::format("float_map {}x{}x{}", height, width, channels); }

void write_map_png(const FloatMap& m, const std::filesystem::path& file) {
  float lo = INFINITY, hi = -INFINITY;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.valid(y, x) && std::isfinite(m.at(y, x))) {
        lo = std::min(lo, m.at(y, x));
        hi = std::max(hi, m.at(y, x));
      }
  if (!(lo <= hi)) lo = hi = 0;
  const bool diverging = lo < 0 && hi > 0;
  const float amp = std::max(std::abs(lo), std::abs(hi));
  cv::Mat img(m.height, m.width, CV_8UC3);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      cv::Vec3b& px = img.at<cv::Vec3b>(y, x);  // BGR
      float v = m.at(y, x);
      if (!m.valid(y, x) || !std::isfinite(v)) { px = {40, 40, 40}; continue; }
      if (diverging) {
        float t = amp > 0 ? v / amp : 0.f;  // -1..1
        auto c = [](float f) { return static_cast<uint8_t>(std::clamp(f, 0.f, 1.f) * 255.f + 0.5f); };
        if (t >= 0) px = {c(1 - t), c(1 - t), 255};
        else px = {255, c(1 + t), c(1 + t)};
      } else {
        float t = hi > lo ? (v - lo) / (hi - lo) : 0.5f;
        auto g = static_cast<uint8_t>(std::clamp(t, 0.f, 1.f) * 255.f + 0.5f);
        px = {g, g, g};
      }
    }
  write_file_atomic(file, encode_png(img.data, img.cols, img.rows, 3, 8));
}

namespace {

// A 16-bit grey PNG keeps 65,536 levels where the 8-bit colour ramp keeps
// 256: for tools that take displacement as PNG but not EXR. Zero is 32768
// and one step is `scale`, written beside it (NAME.png.json) so the values
// can be recovered: value = (pixel - 32768) * scale. Masked texels are 0.
std::vector<std::filesystem::path> write_map_png16(const FloatMap& m, const std::filesystem::path& file) {
  if (m.channels == 3) {
    // Three channels are colours in 0..1 (a normal map's (n + 1) / 2): a
    // 16-bit RGB PNG, each channel scaled by 65535.
    std::vector<uint16_t> bgr(size_t(m.height) * size_t(m.width) * 3);
    for (size_t i = 0; i < bgr.size() / 3; ++i)
      for (size_t c = 0; c < 3; ++c) {
        const float v = m.data[3 * i + 2 - c];  // OpenCV's order: B, G, R
        bgr[3 * i + c] = uint16_t(std::lround(std::clamp(std::isfinite(v) ? double(v) : 0.0, 0.0, 1.0) * 65535.0));
      }
    write_file_atomic(file, encode_png(bgr.data(), m.width, m.height, 3, 16));
    return {file};
  }
  if (m.channels != 1) throw std::runtime_error(fmt::format("a {}-channel float_map has no 16-bit PNG form (1 or 3 channels)", m.channels));
  float amp = 0;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.valid(y, x) && std::isfinite(m.at(y, x))) amp = std::max(amp, std::abs(m.at(y, x)));
  const double scale = amp > 0 ? double(amp) / 32767.0 : 1.0;
  cv::Mat img(m.height, m.width, CV_16UC1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const float v = m.at(y, x);
      img.at<uint16_t>(y, x) = m.valid(y, x) && std::isfinite(v)
                                   ? uint16_t(std::clamp(std::lround(32768.0 + double(v) / scale), 1L, 65535L))
                                   : uint16_t(0);
    }
  write_file_atomic(file, encode_png(img.data, img.cols, img.rows, 1, 16));
  const auto side = std::filesystem::path(file.string() + ".json");
  write_file_atomic(side, fmt::format("{{\"zero\": 32768, \"scale\": {:.9g}, \"masked\": 0, \"value\": \"(pixel - zero) * scale\", "
                                      "\"channel\": 0}}\n",
                                      scale));
  return {file, side};
}

ExrImage exr_of(const FloatMap& m) { return {m.height, m.width, m.channels, m.data, m.mask}; }

}  // namespace

std::vector<std::filesystem::path> FloatMap::export_to(const std::filesystem::path& p) const {
  std::vector<std::filesystem::path> files;
  auto ext = p.extension().string();
  std::vector<size_t> shape{size_t(height), size_t(width)};
  if (channels > 1) shape.push_back(size_t(channels));
  if (ext == ".png16") return write_map_png16(*this, std::filesystem::path(p).replace_extension(".png"));
  if (ext.empty() || ext == ".npy") {
    auto f = with_default_extension(p, ".npy");
    write_npy(f, shape, data.data());
    files.push_back(f);
  }
  if (ext.empty() || ext == ".exr") {
    auto f = ext.empty() ? std::filesystem::path(p.string() + ".exr") : p;
    write_exr(f, exr_of(*this));
    files.push_back(f);
  }
  if (ext.empty() || ext == ".png") {
    auto f = ext.empty() ? std::filesystem::path(p.string() + ".png") : p;
    write_map_png(*this, f);
    files.push_back(f);
  }
  if (files.empty())
    throw std::runtime_error(fmt::format("a float_map exports as .npy, .exr, .png or .png16 (a 16-bit PNG), not '{}'", ext));
  return files;
}

static ValueTypeInfo float_map_info() {
  return {FloatMap::kType, 1, "an H×W×C float map with an optional validity mask",
          [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto m = std::make_shared<FloatMap>();
            m->height = int(r.i64());
            m->width = int(r.i64());
            m->channels = int(r.i64());
            m->data = r.pod_vector<float>();
            m->mask = r.pod_vector<uint8_t>();
            size_t n = size_t(m->height) * size_t(m->width);
            if (m->height < 0 || m->width < 0 || m->channels < 1 || m->data.size() != n * size_t(m->channels) ||
                (!m->mask.empty() && m->mask.size() != n))
              throw CorruptData("float_map sizes disagree");
            return m;
          }};
}
FURROW_VALUE_TYPE(float_map_info);

}  // namespace furrow
