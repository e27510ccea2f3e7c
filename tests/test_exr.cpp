// OpenEXR and 16-bit PNG exports of float maps: what is written reads back
// (values bit-exact in EXR, the mask as alpha, the size), by OpenEXR's own
// reader and OpenCV's independent one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "nodes/values/exr_file.h"
#include "nodes/values/float_map.h"
#include "test_support.h"

namespace fs = std::filesystem;
using furrow::test::TempDir;

namespace {

// A map with both signs, an odd size (not square, not a power of two) and a
// mask with holes: what a wrinkle map in UV space looks like.
furrow::FloatMap sample_map(int h, int w, int c) {
  furrow::FloatMap m(h, w, c);
  m.mask.resize(size_t(h) * size_t(w));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int k = 0; k < c; ++k) m.at(y, x, k) = float(std::sin(0.37 * x + 1.3 * k) * std::cos(0.21 * y) * 1e-3 * (k + 1));
      m.mask[size_t(y) * size_t(w) + size_t(x)] = (x * x + y * y) % 7 != 0;
    }
  return m;
}

}  // namespace

TEST(Exr, AOneChannelMapReadsBackBitExactWithItsMask) {
  TempDir d;
  const auto m = sample_map(37, 53, 1);
  const auto files = m.export_to(d.path / "wrinkles.exr");
  ASSERT_EQ(files.size(), 1u);
  const furrow::ExrImage back = furrow::read_exr(d.path / "wrinkles.exr");
  EXPECT_EQ(back.height, 37);
  EXPECT_EQ(back.width, 53);
  EXPECT_EQ(back.channels, 1);
  ASSERT_EQ(back.data.size(), m.data.size());
  for (size_t i = 0; i < m.data.size(); ++i) ASSERT_EQ(back.data[i], m.data[i]) << "texel " << i;  // 32-bit float, lossless
  ASSERT_EQ(back.mask.size(), m.mask.size());
  for (size_t i = 0; i < m.mask.size(); ++i) ASSERT_EQ(back.mask[i] != 0, m.mask[i] != 0) << "texel " << i;
}

TEST(Exr, OpenCvsOwnReaderSeesTheSameValuesAndAlpha) {
  // An independent reader: OpenCV's EXR codec (its own decoder build of
  // OpenEXR may be disabled; then this says so and stops).
  TempDir d;
  const auto m = sample_map(16, 24, 1);
  m.export_to(d.path / "m.exr");
  cv::Mat img;
  try {
    img = cv::imread((d.path / "m.exr").string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    GTEST_SKIP() << "this OpenCV does not read EXR: " << e.what();
  }
  if (img.empty()) GTEST_SKIP() << "this OpenCV does not read EXR (OPENCV_IO_ENABLE_OPENEXR unset)";
  ASSERT_EQ(img.rows, 16);
  ASSERT_EQ(img.cols, 24);
  ASSERT_EQ(img.depth(), CV_32F);
  ASSERT_GE(img.channels(), 2);  // Y and A
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x) {
      const float* px = img.ptr<float>(y) + x * img.channels();
      EXPECT_FLOAT_EQ(px[0], m.at(y, x));
      EXPECT_EQ(px[img.channels() - 1] > 0.5f, m.valid(y, x));
    }
}

TEST(Exr, ThreeChannelsAreRgbAndAMapWithoutMaskHasNoAlpha) {
  TempDir d;
  auto m = sample_map(9, 11, 3);
  m.mask.clear();
  m.export_to(d.path / "rgb.exr");
  const auto back = furrow::read_exr(d.path / "rgb.exr");
  EXPECT_EQ(back.channels, 3);
  EXPECT_TRUE(back.mask.empty());
  for (size_t i = 0; i < m.data.size(); ++i) ASSERT_EQ(back.data[i], m.data[i]);
}

TEST(Exr, AMapWithoutExtensionExportsNpyExrAndPng) {
  TempDir d;
  const auto files = sample_map(8, 8, 1).export_to(d.path / "map");
  std::set<std::string> names;
  for (auto& f : files) names.insert(f.filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"map.npy", "map.exr", "map.png"}));
}

TEST(Exr, BrokenFilesAreErrorsNamingTheFile) {
  TempDir d;
  const auto f = d.write("bad.exr", "not an exr file at all");
  try {
    furrow::read_exr(f);
    FAIL() << "read a broken file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.exr"), std::string::npos) << e.what();
  }
  // Truncated after a real header: half a file.
  sample_map(32, 32, 1).export_to(d.path / "whole.exr");
  std::string bytes = furrow::test::read_text(d.path / "whole.exr");
  std::ofstream(d.path / "half.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(furrow::read_exr(d.path / "half.exr"), std::runtime_error);
}

TEST(Png16, ValuesComeBackWithinHalfAStepOfItsScale) {
  TempDir d;
  const auto m = sample_map(20, 30, 1);
  const auto files = m.export_to(d.path / "disp.png16");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "disp.png");
  const cv::Mat img = cv::imread((d.path / "disp.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(img.type(), CV_16UC1);
  const auto side = nlohmann::json::parse(furrow::test::read_text(d.path / "disp.png.json"));
  const double scale = side["scale"], zero = side["zero"];
  float amp = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x)
      if (m.valid(y, x)) amp = std::max(amp, std::abs(m.at(y, x)));
  EXPECT_NEAR(scale, amp / 32767.0, 1e-12);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      const uint16_t p = img.at<uint16_t>(y, x);
      if (!m.valid(y, x)) {
        EXPECT_EQ(p, 0);
        continue;
      }
      EXPECT_NEAR((double(p) - zero) * scale, m.at(y, x), 0.5 * scale + 1e-12) << y << "," << x;
    }
}
