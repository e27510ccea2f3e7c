#include "nodes/values/exr_file.h"

#include <fmt/format.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "base/io/atomic_file.h"

namespace furrow {

namespace {

// OpenEXR writes through an OStream; this one collects the bytes so the file
// appears whole, by write_file_atomic's rename, or not at all.
class MemoryStream final : public Imf::OStream {
 public:
  MemoryStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    if (pos_ + size_t(n) > bytes_.size()) bytes_.resize(pos_ + size_t(n));
    std::memcpy(bytes_.data() + pos_, c, size_t(n));
    pos_ += size_t(n);
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = size_t(pos); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  size_t pos_ = 0;
};

std::vector<std::string> channel_names(int channels) {
  if (channels == 1) return {"Y"};
  if (channels == 3) return {"R", "G", "B"};
  std::vector<std::string> names;
  for (int c = 0; c < channels; ++c) names.push_back(fmt::format("C{}", c));
  return names;
}

}  // namespace

void write_exr(const std::filesystem::path& file, const ExrImage& img) {
  if (img.height <= 0 || img.width <= 0 || img.channels <= 0)
    throw std::runtime_error(fmt::format("{}: cannot write an EXR of {}x{}x{}", file.string(), img.height, img.width, img.channels));
  const size_t texels = size_t(img.height) * size_t(img.width);
  if (img.data.size() != texels * size_t(img.channels) || (!img.mask.empty() && img.mask.size() != texels))
    throw std::runtime_error(fmt::format("{}: map data and size disagree", file.string()));
  const auto names = channel_names(img.channels);
  std::vector<float> alpha;
  if (!img.mask.empty()) {
    alpha.resize(texels);
    for (size_t i = 0; i < texels; ++i) alpha[i] = img.mask[i] ? 1.f : 0.f;
  }
  try {
    Imf::Header header(img.width, img.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    const size_t xs = sizeof(float) * size_t(img.channels), ys = xs * size_t(img.width);
    for (int c = 0; c < img.channels; ++c) {
      header.channels().insert(names[size_t(c)], Imf::Channel(Imf::FLOAT));
      fb.insert(names[size_t(c)], Imf::Slice(Imf::FLOAT, (char*)(img.data.data() + c), xs, ys));
    }
    if (!alpha.empty()) {
      header.channels().insert("A", Imf::Channel(Imf::FLOAT));
      fb.insert("A", Imf::Slice(Imf::FLOAT, (char*)alpha.data(), sizeof(float), sizeof(float) * size_t(img.width)));
    }
    MemoryStream out;
    {
      Imf::OutputFile exr(out, header, 1);
      exr.setFrameBuffer(fb);
      exr.writePixels(img.height);
    }  // the file's line offset table is written as it closes
    write_file_atomic(file, out.bytes());
  } catch (const Iex::BaseExc& e) {
    throw std::runtime_error(fmt::format("{}: OpenEXR: {}", file.string(), e.what()));
  }
}

ExrImage read_exr(const std::filesystem::path& file) {
  try {
    Imf::InputFile exr(file.c_str(), 1);
    const Imath::Box2i dw = exr.header().dataWindow();
    ExrImage img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    const Imf::ChannelList& list = exr.header().channels();
    std::vector<std::string> names;
    for (const char* n : {"Y", "R", "G", "B"})
      if (list.findChannel(n)) names.push_back(n);
    if (names.size() > 1 && list.findChannel("Y")) names = {"Y"};  // luminance wins over a stray colour channel
    if (names.empty())
      for (int c = 0; list.findChannel(fmt::format("C{}", c).c_str()); ++c) names.push_back(fmt::format("C{}", c));
    if (names.empty()) throw std::runtime_error(fmt::format("{}: no Y, R/G/B or C0.. channel", file.string()));
    img.channels = int(names.size());
    const size_t texels = size_t(img.height) * size_t(img.width);
    img.data.assign(texels * names.size(), 0.f);
    std::vector<float> alpha;
    const bool has_alpha = list.findChannel("A") != nullptr;
    if (has_alpha) alpha.assign(texels, 1.f);
    Imf::FrameBuffer fb;
    const size_t xs = sizeof(float) * names.size(), ys = xs * size_t(img.width);
    // The slices' base points at texel (0, 0) of the data window, wherever it starts.
    const ptrdiff_t origin = ptrdiff_t(dw.min.y) * ptrdiff_t(ys) + ptrdiff_t(dw.min.x) * ptrdiff_t(xs);
    for (size_t c = 0; c < names.size(); ++c)
      fb.insert(names[c], Imf::Slice(Imf::FLOAT, (char*)(img.data.data() + c) - origin, xs, ys));
    if (has_alpha) {
      const ptrdiff_t a_origin = ptrdiff_t(dw.min.y) * ptrdiff_t(sizeof(float) * size_t(img.width)) + ptrdiff_t(dw.min.x) * ptrdiff_t(sizeof(float));
      fb.insert("A", Imf::Slice(Imf::FLOAT, (char*)alpha.data() - a_origin, sizeof(float), sizeof(float) * size_t(img.width)));
    }
    exr.setFrameBuffer(fb);
    exr.readPixels(dw.min.y, dw.max.y);
    if (has_alpha) {
      img.mask.resize(texels);
      for (size_t i = 0; i < texels; ++i) img.mask[i] = alpha[i] > 0.5f;
    }
    return img;
  } catch (const Iex::BaseExc& e) {
    throw std::runtime_error(fmt::format("{}: OpenEXR: {}", file.string(), e.what()));
  }
}

}  // namespace furrow
