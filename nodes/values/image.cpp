#include "nodes/values/image.h"

#include <fmt/format.h>

#include "base/io/image_codec.h"
#include "graph/api/registry.h"

namespace furrow {

void Image::hash(Hasher& h) const {
  h.add(int64_t(height)).add(int64_t(width)).add(int64_t(channels));
  h.add(std::string_view(reinterpret_cast<const char*>(pixels.data()), pixels.size()));
}

void Image::serialize(BinaryWriter& w) const {
  w.i64(height);
  w.i64(width);
  w.i64(channels);
  w.pod_vector(pixels);
}

std::vector<std::filesystem::path> Image::export_to(const std::filesystem::path& p) const {
  auto file = with_default_extension(p, ".png");
  const std::string ext = file.extension().string();
  if (ext != ".png" && ext != ".jpg") throw std::runtime_error("an image exports as .png or .jpg, not '" + ext + "'");
  write_file_atomic(file, ext == ".png" ? encode_png(pixels.data(), width, height, channels, 8)
                                        : encode_jpeg(pixels.data(), width, height, channels, 95));
  return {file};
}

std::string Image::summary() const { return fmt::format("image {}x{}x{}", width, height, channels); }

static ValueTypeInfo image_info() {
  return {Image::kType, 1, "an 8-bit image (grey or BGR), exported as PNG", [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto im = std::make_shared<Image>();
            im->height = int(r.i64()), im->width = int(r.i64()), im->channels = int(r.i64());
            im->pixels = r.pod_vector<uint8_t>();
            if (im->height < 0 || im->width < 0 || (im->channels != 1 && im->channels != 3) ||
                im->pixels.size() != size_t(im->height) * size_t(im->width) * size_t(im->channels))
              throw CorruptData("image shape does not match its pixels");
            return im;
          }};
}
FURROW_VALUE_TYPE(image_info);

}  // namespace furrow
