// PNG and JPEG on libpng and libjpeg-turbo (base/io/image_codec.h), checked
// against OpenCV's imgcodecs as the independent reader and writer: channel
// order, 16-bit byte order, alpha, lossy error bounds, and damaged files.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/io/image_codec.h"

using namespace furrow;

namespace {

// A pattern whose every channel differs, so a swapped channel shows.
cv::Mat pattern(int rows, int cols, int type) {
  cv::Mat m(rows, cols, type);
  const int ch = m.channels();
  const bool wide = m.depth() == CV_16U;
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (int c = 0; c < ch; ++c) {
        const int v = (x * 7 + y * 13 + c * 61) % 256;
        if (wide) m.ptr<uint16_t>(y)[x * ch + c] = uint16_t(v * 257 + c * 3 + (x & 1));  // low byte carries detail
        else m.ptr<uint8_t>(y)[x * ch + c] = uint8_t(v);
      }
  return m;
}

std::vector<uchar> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

cv::Mat mat_of(const DecodedImage& im) {
  const int depth = im.bit_depth == 16 ? CV_16U : CV_8U;
  return cv::Mat(im.height, im.width, CV_MAKETYPE(depth, im.channels), const_cast<uint8_t*>(im.pixels.data())).clone();
}

double max_abs_diff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

}  // namespace

TEST(ImageCodec, PngIsWhatOpenCvReadsAndReadsWhatOpenCvWrites) {
  for (int type : {CV_8UC1, CV_8UC2, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    SCOPED_TRACE(cv::typeToString(type));
    const cv::Mat m = pattern(23, 37, type);
    const std::string png = encode_png(m.data, m.cols, m.rows, m.channels(), m.depth() == CV_16U ? 16 : 8);
    ASSERT_EQ(png.substr(1, 3), "PNG");
    if (m.channels() != 2) {  // OpenCV reads grey + alpha as BGRA: compared below through our reader only
      const cv::Mat theirs = cv::imdecode(bytes_of(png), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(theirs.type(), m.type());
      EXPECT_EQ(max_abs_diff(theirs, m), 0) << "OpenCV reads back other pixels";
    }
    const cv::Mat ours = mat_of(decode_image(png, "ours.png"));
    EXPECT_EQ(max_abs_diff(ours, m), 0) << "our reader reads back other pixels";
    if (m.channels() != 2) {
      std::vector<uchar> theirs_png;
      ASSERT_TRUE(cv::imencode(".png", m, theirs_png));
      const cv::Mat back = mat_of(decode_image(std::string(theirs_png.begin(), theirs_png.end()), "opencv.png"));
      EXPECT_EQ(max_abs_diff(back, m), 0) << "our reader misreads OpenCV's PNG";
    }
  }
}

TEST(ImageCodec, JpegStaysCloseBothWays) {
  for (int type : {CV_8UC1, CV_8UC3}) {
    SCOPED_TRACE(cv::typeToString(type));
    cv::Mat m(48, 64, type);
    for (int y = 0; y < m.rows; ++y)  // smooth, as JPEG is meant for
      for (int x = 0; x < m.cols; ++x)
        for (int c = 0; c < m.channels(); ++c) m.ptr<uint8_t>(y)[x * m.channels() + c] = uint8_t(40 + 2 * x + y + 50 * c);
    const std::string jpg = encode_jpeg(m.data, m.cols, m.rows, m.channels(), 90);
    const cv::Mat theirs = cv::imdecode(bytes_of(jpg), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(theirs.type(), m.type());
    EXPECT_LT(cv::norm(theirs, m, cv::NORM_L1) / double(m.total() * m.channels()), 5.0) << "a channel is swapped or lost (channels differ by 50)";
    const cv::Mat ours = mat_of(decode_image(jpg, "ours.jpg"));
    EXPECT_EQ(max_abs_diff(ours, theirs), 0) << "the same libjpeg decodes the same pixels";
  }
}

TEST(ImageCodec, EightBitViewScalesSixteenBitAndDropsAlpha) {
  DecodedImage im;
  im.width = 2, im.height = 1, im.channels = 2, im.bit_depth = 16;
  const uint16_t px[4] = {65535, 1000, 32768, 7};
  im.pixels.assign(reinterpret_cast<const uint8_t*>(px), reinterpret_cast<const uint8_t*>(px) + sizeof px);
  const DecodedImage e = to_8bit_grey_or_bgr(im);
  ASSERT_EQ(e.channels, 1);
  ASSERT_EQ(e.pixels.size(), 2u);
  EXPECT_EQ(e.pixels[0], 255);
  EXPECT_EQ(e.pixels[1], 128);  // 32768 * 255 / 65535 = 127.5, rounded
}

TEST(ImageCodec, DamagedFilesAreErrorsNamingThem) {
  const cv::Mat m = pattern(16, 16, CV_8UC3);
  const std::string png = encode_png(m.data, m.cols, m.rows, 3, 8);
  const std::string jpg = encode_jpeg(m.data, m.cols, m.rows, 3, 80);
  auto message = [](const std::string& bytes) {
    try {
      decode_image(bytes, "frame_7.png");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const std::string& bad : {png.substr(0, png.size() / 2), png.substr(0, 20), jpg.substr(0, 3) + std::string(10, 'x'),
                                 std::string("GIF89a...."), std::string()}) {
    const std::string m = message(bad);
    EXPECT_NE(m.find("frame_7.png"), std::string::npos) << m;
  }
  std::string flipped = png;
  flipped[png.size() / 2] ^= 0x55;  // inside the compressed data: the CRC check catches it
  EXPECT_NE(message(flipped).find("not a readable PNG"), std::string::npos) << message(flipped);
  EXPECT_THROW(encode_png(m.data, 0, 16, 3, 8), std::runtime_error);
  EXPECT_THROW(encode_png(m.data, 16, 16, 3, 12), std::runtime_error);
  EXPECT_THROW(encode_jpeg(m.data, 16, 16, 4, 80), std::runtime_error);
  EXPECT_THROW(read_image_file("/nonexistent/x.png"), std::runtime_error);
}
