// Video encoding: frames -> Motion-JPEG AVI -> frames (OpenCV's reader as
// the independent check), determinism, bad input, and the video value's
// cache round trip and export.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "graph/api/registry.h"
#include "nodes/adapters/builtin_module.h"
#include "nodes/values/video.h"
#include "nodes/stages/video/video_encoding.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

// A disc moving across a gradient, frame t of n.
cv::Mat moving_disc(int t, int width = 96, int height = 64) {
  cv::Mat m(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(x * 2), uchar(y * 3), 128);
  cv::circle(m, cv::Point(10 + 6 * t, height / 2), 9, cv::Scalar(250, 250, 250), cv::FILLED);
  return m;
}

}  // namespace

TEST(Video, MotionJpegRoundTripsFramesCountAndRate) {
  TempDir d;
  std::vector<cv::Mat> frames;
  for (int t = 0; t < 12; ++t) frames.push_back(moving_disc(t));
  const std::string avi = encode_mjpeg_avi(frames, 24.0, d.path / "scratch" / "v.avi");
  EXPECT_FALSE(fs::exists(d.path / "scratch" / "v.avi"));  // the scratch file is gone
  ASSERT_GT(avi.size(), 1000u);
  EXPECT_EQ(avi.substr(0, 4), "RIFF");
  EXPECT_EQ(avi.substr(8, 4), "AVI ");
  const fs::path file = d.path / "back.avi";
  write_file_atomic(file, avi);
  cv::VideoCapture cap(file.string(), cv::CAP_OPENCV_MJPEG);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 24.0, 1e-6);
  int n = 0;
  cv::Mat got;
  while (cap.read(got)) {
    ASSERT_LT(n, 12);
    ASSERT_EQ(got.size(), frames[n].size());
    cv::Mat diff;
    cv::absdiff(got, frames[n], diff);
    EXPECT_LT(cv::mean(diff)[0], 3.0) << "frame " << n;  // JPEG at quality 90
    // The disc is where frame n put it, not where its neighbours did.
    const cv::Vec3b centre = got.at<cv::Vec3b>(32, 10 + 6 * n);
    EXPECT_GT(centre[1], 200) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, 12);
  // Same frames, same bytes.
  EXPECT_EQ(encode_mjpeg_avi(frames, 24.0, d.path / "again.avi"), avi);
}

// Busy frames (noise) decode cleanly: OpenCV 4.6's own MJPEG encoder
// truncated about one frame in 40 of these (libjpeg on stderr: "Corrupt
// JPEG data: premature end of data segment"), so the decoder's messages
// are the check.
TEST(Video, BusyFramesDecodeWithoutCorruption) {
  TempDir d;
  cv::RNG rng(1);
  std::vector<cv::Mat> frames;
  for (int t = 0; t < 200; ++t) {
    cv::Mat m(200, 160, CV_8UC3, cv::Scalar(255, 255, 255)), noise(200, 160, CV_8UC3);
    cv::circle(m, cv::Point(80, 100), 53, cv::Scalar(120, 150, 200), cv::FILLED);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 30);
    frames.push_back(m - noise);
  }
  const fs::path file = d.path / "busy.avi";
  write_file_atomic(file, encode_mjpeg_avi(frames, 30, d.path / "s.avi"));
  // Catch what the decoder prints while reading every frame back.
  const fs::path log = d.path / "decoder.log";
  std::fflush(stderr);
  const int saved = ::dup(2), sink = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(sink, 2);
  int n = 0;
  {
    cv::VideoCapture cap(file.string(), cv::CAP_OPENCV_MJPEG);
    for (cv::Mat got; cap.read(got);) ++n;
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(sink), ::close(saved);
  EXPECT_EQ(n, 200);
  const std::string messages = furrow::test::read_text(log);
  EXPECT_EQ(messages.find("Corrupt JPEG"), std::string::npos) << messages.substr(0, 400);
}

TEST(Video, BadFramesAreNamed) {
  TempDir d;
  std::vector<cv::Mat> frames = {moving_disc(0), moving_disc(1), moving_disc(2), moving_disc(3, 80, 64)};
  try {
    encode_mjpeg_avi(frames, 30, d.path / "v.avi");
    FAIL() << "a frame of another size was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3 is 80x64x3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(encode_mjpeg_avi({}, 30, d.path / "v.avi"), std::invalid_argument);
  EXPECT_THROW(encode_mjpeg_avi({moving_disc(0)}, 0, d.path / "v.avi"), std::invalid_argument);
}

TEST(Video, ValueRoundTripsThroughTheCacheFormatAndExportsTheFile) {
  TempDir d;
  Video v;
  v.width = 96, v.height = 64, v.frames = 2, v.fps = 12.5;
  v.avi = encode_mjpeg_avi({moving_disc(0), moving_disc(1)}, 12.5, d.path / "s.avi");
  BinaryWriter w;
  v.serialize(w);
  BinaryReader r(w.data());
  auto& reg = builtin_registry();
  auto back = value_cast<Video>(reg.deserialize("video", reg.value_type_version("video"), r));
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(back->avi, v.avi);
  EXPECT_EQ(back->fps, 12.5);
  EXPECT_EQ(back->frames, 2);
  const auto files = back->export_to(d.path / "clip");
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0], d.path / "clip.avi");
  EXPECT_EQ(furrow::test::read_text(files[0]), v.avi);
  EXPECT_THROW(back->export_to(d.path / "clip.mp4"), std::runtime_error);
}

// The stages that write or decode video are a module loaded on first use
// (nodes/adapters/builtin_module.cpp declares its types): loading it must add exactly
// the types it declared, or a graph would find one only after something
// else loaded the module.
TEST(VideoModule, DeclaresExactlyTheTypesItRegisters) {
  Registry& r = builtin_registry();
  const auto loaded = r.loaded_modules();
  ASSERT_EQ(std::count(loaded.begin(), loaded.end(), "video"), 0) << "nothing has named a video type yet";
  const std::vector<std::string> before = r.node_type_names();  // built-in and declared
  r.load_module("video");
  const auto now = r.loaded_modules();
  EXPECT_EQ(std::count(now.begin(), now.end(), "video"), 1);
  EXPECT_EQ(r.node_type_names(), before) << "a type the module registers is not declared, or the reverse";
  for (const char* t : {"capture.ingest", "capture.synthesize", "video.encode"}) {
    const NodeType* n = r.find_node(t);
    ASSERT_NE(n, nullptr) << t;
    EXPECT_EQ(n->origin, "builtin") << t;
  }
  EXPECT_THROW(r.load_module("no such module"), std::runtime_error);
}

// The run page's WebM comes from the video module, which the first call
// loads; OpenCV's reader checks the result independently.
TEST(VideoModule, TranscodesToWebmForTheRunPage) {
  TempDir d;
  std::vector<cv::Mat> frames;
  for (int t = 0; t < 8; ++t) frames.push_back(moving_disc(t));
  write_file_atomic(d.path / "v.avi", encode_mjpeg_avi(frames, 12.0, d.path / "scratch.avi"));
  std::string why;
  ASSERT_TRUE(transcode_video_to_webm(d.path / "v.avi", d.path / "page" / "v.webm", why)) << why;
  const auto loaded = builtin_registry().loaded_modules();
  EXPECT_EQ(std::count(loaded.begin(), loaded.end(), "video"), 1);
  EXPECT_FALSE(fs::exists(d.path / "page" / "v.webm.partial.webm"));
  std::ifstream in(d.path / "page" / "v.webm", std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), std::string("\x1a\x45\xdf\xa3", 4)) << "an EBML (Matroska/WebM) file";
  cv::VideoCapture cap((d.path / "page" / "v.webm").string());
  ASSERT_TRUE(cap.isOpened());
  int n = 0;
  cv::Mat got;
  while (cap.read(got)) {
    ASSERT_EQ(got.size(), frames[0].size());
    ++n;
  }
  EXPECT_EQ(n, 8);
  EXPECT_FALSE(transcode_video_to_webm(d.path / "missing.avi", d.path / "page" / "m.webm", why));
  EXPECT_NE(why.find("missing.avi"), std::string::npos) << why;
}
