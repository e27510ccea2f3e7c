#pragma once
// PNG and JPEG in and out of memory, on libpng and libjpeg-turbo directly.
// Why not OpenCV's imgcodecs: loading it pulls 140 shared libraries (GDAL
// and its world) and costs about 0.14 s at every start of `furrow`, for the
// two formats Furrow writes. Pixels are row-major with channels interleaved,
// colour in OpenCV's order (B, G, R and A), so a cv::Mat's data can be passed
// as it is; 16-bit samples are native uint16.
//
//   std::string png = encode_png(mat.data, mat.cols, mat.rows, mat.channels(), 8);
//   DecodedImage im = decode_image(png, "render.png");   // PNG or JPEG, by signature
//   std::string jpg = encode_jpeg(im.pixels.data(), im.width, im.height, im.channels, 85);
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace furrow {

struct DecodedImage {
  int width = 0, height = 0;
  int channels = 0;   // 1 grey, 2 grey + alpha, 3 BGR, 4 BGRA
  int bit_depth = 8;  // 8 or 16 (PNG only); palettes and 1-4 bit grey come as 8
  std::vector<uint8_t> pixels;
};

// channels 1, 2, 3 or 4; bit_depth 8 or 16. Throws std::runtime_error on a
// size or depth it cannot write.
std::string encode_png(const void* pixels, int width, int height, int channels, int bit_depth);

// 8-bit grey (1 channel) or BGR (3); quality 1..100.
std::string encode_jpeg(const uint8_t* pixels, int width, int height, int channels, int quality);

// PNG or JPEG, told apart by their signatures. `what` (a file name) is
// named in the error for anything else or a damaged file.
DecodedImage decode_image(std::string_view bytes, const std::string& what);
DecodedImage read_image_file(const std::filesystem::path& file);

// The same image with 8-bit samples (16-bit ones scaled by 255/65535) and
// no alpha (dropped), as 1 or 3 channels: what a thumbnail takes.
DecodedImage to_8bit_grey_or_bgr(const DecodedImage& image);

}  // namespace furrow
