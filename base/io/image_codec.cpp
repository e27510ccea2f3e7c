#include "base/io/image_codec.h"

#include <fmt/format.h>
#include <jpeglib.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace furrow {

// Both libraries report errors by longjmp. Every function below that calls
// setjmp keeps no automatic object with a destructor: what outlives a jump
// (buffers, messages) belongs to its caller, so a jump skips no destructor.
namespace {

// A decoded image larger than this is refused before any allocation: a
// damaged header must not ask for terabytes.
constexpr size_t kMaxDecodedBytes = size_t(1) << 31;

bool little_endian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// ---- PNG ------------------------------------------------------------------

struct PngIo {
  std::string* out = nullptr;  // writing
  std::string_view in;         // reading
  size_t at = 0;
  std::string error;
};

void png_error_cb(png_structp png, png_const_charp msg) {
  static_cast<PngIo*>(png_get_error_ptr(png))->error = msg;
  std::longjmp(png_jmpbuf(png), 1);
}
void png_warning_cb(png_structp, png_const_charp) {}  // e.g. "iCCP: known incorrect sRGB profile": harmless
void png_write_cb(png_structp png, png_bytep data, png_size_t n) {
  static_cast<PngIo*>(png_get_io_ptr(png))->out->append(reinterpret_cast<const char*>(data), n);
}
void png_flush_cb(png_structp) {}
void png_read_cb(png_structp png, png_bytep data, png_size_t n) {
  auto* io = static_cast<PngIo*>(png_get_io_ptr(png));
  if (io->in.size() - io->at < n) png_error(png, "the file ends inside the image");
  std::memcpy(data, io->in.data() + io->at, n);
  io->at += n;
}

bool png_write_all(png_structp png, png_infop info, int width, int height, int color_type, int bit_depth,
                   png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Fast: exports are written every run and frame; size matters less.
  png_set_compression_level(png, 1);
  png_write_info(png, info);
  if (color_type & PNG_COLOR_MASK_COLOR) png_set_bgr(png);
  if (bit_depth == 16 && little_endian()) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

// Reads the header and sets the transformations (palette and low-bit grey
// to 8 bits, colour as BGR, 16-bit samples native), then the pixels into
// `pixels`, which it sizes.
bool png_read_all(png_structp png, png_infop info, DecodedImage& out, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  png_set_expand(png);
  png_set_interlace_handling(png);
  if (png_get_bit_depth(png, info) == 16 && little_endian()) png_set_swap(png);
  png_set_bgr(png);
  png_read_update_info(png, info);
  out.width = int(png_get_image_width(png, info));
  out.height = int(png_get_image_height(png, info));
  out.channels = int(png_get_channels(png, info));
  out.bit_depth = int(png_get_bit_depth(png, info));
  const size_t row_bytes = png_get_rowbytes(png, info);
  if (out.height > 0 && row_bytes > kMaxDecodedBytes / size_t(out.height)) png_error(png, "the image is too large");
  out.pixels.resize(row_bytes * size_t(out.height));
  rows.resize(size_t(out.height));
  for (int y = 0; y < out.height; ++y) rows[size_t(y)] = out.pixels.data() + row_bytes * size_t(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  return true;
}

DecodedImage decode_png(std::string_view bytes, const std::string& what) {
  PngIo io;
  io.in = bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, png_error_cb, png_warning_cb);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw std::runtime_error(what + ": out of memory decoding PNG");
  }
  png_set_read_fn(png, &io, png_read_cb);
  DecodedImage out;
  std::vector<png_bytep> rows;
  const bool ok = png_read_all(png, info, out, rows);
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw std::runtime_error(fmt::format("{}: not a readable PNG ({})", what, io.error));
  return out;
}

// ---- JPEG -----------------------------------------------------------------

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_error_cb(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}
void jpeg_quiet_cb(j_common_ptr, int) {}  // warnings (corrupt-data hints) are not printed

bool jpeg_encode_all(jpeg_compress_struct& c, JpegError& err, const uint8_t* pixels, int width, int height,
                     int channels, int quality, unsigned char** buf, unsigned long* size) {
  if (setjmp(err.jump)) return false;
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, buf, size);
  c.image_width = JDIMENSION(width);
  c.image_height = JDIMENSION(height);
  c.input_components = channels;
  c.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  const size_t stride = size_t(width) * size_t(channels);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels + stride * c.next_scanline);
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  return true;
}

bool jpeg_decode_all(jpeg_decompress_struct& d, JpegError& err, std::string_view bytes, DecodedImage& out) {
  if (setjmp(err.jump)) return false;
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d, TRUE);
  d.out_color_space = d.num_components == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&d);
  out.width = int(d.output_width), out.height = int(d.output_height), out.channels = d.output_components;
  out.bit_depth = 8;
  const size_t stride = size_t(out.width) * size_t(out.channels);
  if (out.height > 0 && stride > kMaxDecodedBytes / size_t(out.height)) {
    std::snprintf(err.message, sizeof err.message, "the image is too large");
    return false;
  }
  out.pixels.resize(stride * size_t(out.height));
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = out.pixels.data() + stride * d.output_scanline;
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  return true;
}

DecodedImage decode_jpeg(std::string_view bytes, const std::string& what) {
  jpeg_decompress_struct d{};
  JpegError err{};
  d.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_error_cb;
  err.mgr.emit_message = jpeg_quiet_cb;
  DecodedImage out;
  const bool ok = jpeg_decode_all(d, err, bytes, out);
  jpeg_destroy_decompress(&d);
  if (!ok) throw std::runtime_error(fmt::format("{}: not a readable JPEG ({})", what, err.message));
  return out;
}

}  // namespace

std::string encode_png(const void* pixels, int width, int height, int channels, int bit_depth) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || (bit_depth != 8 && bit_depth != 16))
    throw std::runtime_error(fmt::format("cannot write a {}x{} PNG of {} channels at {} bits", width, height, channels, bit_depth));
  static const int kColorType[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  std::string out;
  PngIo io;
  io.out = &out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, png_error_cb, png_warning_cb);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("out of memory encoding PNG");
  }
  png_set_write_fn(png, &io, png_write_cb, png_flush_cb);
  const size_t stride = size_t(width) * size_t(channels) * size_t(bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (int y = 0; y < height; ++y)
    rows[size_t(y)] = const_cast<png_bytep>(static_cast<const uint8_t*>(pixels) + stride * size_t(y));
  const bool ok = png_write_all(png, info, width, height, kColorType[channels - 1], bit_depth, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw std::runtime_error("PNG encoding failed: " + io.error);
  return out;
}

std::string encode_jpeg(const uint8_t* pixels, int width, int height, int channels, int quality) {
  if (width <= 0 || height <= 0 || (channels != 1 && channels != 3) || quality < 1 || quality > 100)
    throw std::runtime_error(fmt::format("cannot write a {}x{} JPEG of {} channels at quality {}", width, height, channels, quality));
  jpeg_compress_struct c{};
  JpegError err{};
  c.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_error_cb;
  err.mgr.emit_message = jpeg_quiet_cb;
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  const bool ok = jpeg_encode_all(c, err, pixels, width, height, channels, quality, &buf, &size);
  jpeg_destroy_compress(&c);
  std::string out = ok ? std::string(reinterpret_cast<const char*>(buf), size) : std::string();
  std::free(buf);  // jpeg_mem_dest's buffer is malloc'd and ours to free
  if (!ok) throw std::runtime_error(std::string("JPEG encoding failed: ") + err.message);
  return out;
}

DecodedImage decode_image(std::string_view bytes, const std::string& what) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return decode_png(bytes, what);
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff && static_cast<unsigned char>(bytes[1]) == 0xd8 &&
      static_cast<unsigned char>(bytes[2]) == 0xff)
    return decode_jpeg(bytes, what);
  throw std::runtime_error(what + ": neither a PNG nor a JPEG file");
}

DecodedImage read_image_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot be opened");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(file.string() + ": read failed");
  return decode_image(bytes, file.string());
}

DecodedImage to_8bit_grey_or_bgr(const DecodedImage& im) {
  DecodedImage out;
  out.width = im.width, out.height = im.height, out.bit_depth = 8;
  out.channels = im.channels <= 2 ? 1 : 3;
  const size_t n = size_t(im.width) * size_t(im.height);
  out.pixels.resize(n * size_t(out.channels));
  const bool wide = im.bit_depth == 16;
  auto sample = [&](size_t i) -> uint8_t {
    if (!wide) return im.pixels[i];
    uint16_t v;
    std::memcpy(&v, im.pixels.data() + 2 * i, 2);
    return uint8_t((uint32_t(v) * 255 + 32767) / 65535);
  };
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < out.channels; ++c) out.pixels[p * size_t(out.channels) + size_t(c)] = sample(p * size_t(im.channels) + size_t(c));
  return out;
}

}  // namespace furrow
