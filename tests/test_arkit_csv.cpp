// ARKit weight tracks in the Live Link Face layout (nodes/stages/performance/arkit_csv.h):
// columns read by name, timecodes with a fraction of a frame, resampling,
// and every malformed file a clear error naming the file and line.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>

#include <filesystem>
#include <sstream>

#include "base/io/npy.h"
#include "nodes/stages/performance/arkit_csv.h"
#include "run_furrow.h"
#include "test_support.h"

using namespace furrow;
namespace fs = std::filesystem;

namespace {

// The header as Live Link Face writes it: its own order of the 52 names (JawRight before
// JawLeft, the mouth's Right before Left), then the head's and eyes' rotations.
std::string live_link_header() {
  return "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,EyeSquintLeft,"
         "EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,"
         "JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,MouthSmileLeft,"
         "MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,MouthStretchLeft,MouthStretchRight,"
         "MouthRollLower,MouthRollUpper,MouthShrugLower,MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,"
         "MouthLowerDownRight,MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,"
         "BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,"
         "HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll";
}

// A row: the timecode, the count 61, JawRight = a, JawLeft = b, JawOpen = c, EyeBlinkLeft = d, the rest 0.
std::string row(const std::string& timecode, double jaw_right, double jaw_left, double jaw_open, double blink_left) {
  std::vector<std::string> cells = {timecode, "61"};
  for (int c = 2; c < 63; ++c) cells.push_back("0");
  cells[2] = fmt::format("{}", blink_left);
  cells[17] = fmt::format("{}", jaw_right), cells[18] = fmt::format("{}", jaw_left), cells[19] = fmt::format("{}", jaw_open);
  return fmt::format("{}", fmt::join(cells, ","));
}

double weight(const WeightTrack& t, Eigen::Index frame, const std::string& name) {
  const auto at = std::find(t.names.begin(), t.names.end(), name);
  EXPECT_NE(at, t.names.end()) << name;
  return t.weights(frame, Eigen::Index(at - t.names.begin()));
}

std::string error_of(const test::TempDir& d, const std::string& name, const std::string& text) {
  d.write(name, text);
  std::vector<std::string> warnings;
  try {
    read_arkit_csv(d.path / name, {}, warnings);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(ArkitCsv, ColumnsAreReadByNameAndTimecodesCountFramesWithTheirFraction) {
  EXPECT_EQ(furrow_expression_name("EyeBlinkLeft"), "eyeBlink_L");
  EXPECT_EQ(furrow_expression_name("MouthSmileRight"), "mouthSmile_R");
  EXPECT_EQ(furrow_expression_name("JawOpen"), "jawOpen");
  EXPECT_EQ(furrow_expression_name("BrowInnerUp"), "browInnerUp");
  EXPECT_EQ(furrow_expression_name("JawLeft"), "jawLeft");  // a direction, not a side (ICT's spelling)
  EXPECT_EQ(furrow_expression_name("MouthRight"), "mouthRight");
  EXPECT_EQ(arkit_blendshape_names().size(), 52u);
  // Rigs' target names: a blendshape node or namespace before the name, either spelling.
  EXPECT_EQ(rig_expression_name("blendShape1.eyeBlink_L"), "eyeBlink_L");
  EXPECT_EQ(rig_expression_name("head:EyeBlinkLeft"), "eyeBlink_L");
  EXPECT_EQ(rig_expression_name("eyeBlinkLeft"), "eyeBlink_L");
  EXPECT_EQ(rig_expression_name("jawLeft"), "jawLeft");
  test::TempDir d;
  d.write("take.csv", live_link_header() + "\r\n" + row("00:00:10:00.000", 0.1, 0.2, 0.5, 1) + "\r\n" +
                          row("00:00:10:01.000", 0.1, 0.2, 0.6, 0.5) + "\r\n" + row("00:00:10:02.500", 0.1, 0.2, 0.7, 0) + "\r\n");
  std::vector<std::string> warnings;
  const WeightTrack t = read_arkit_csv(d.path / "take.csv", {60}, warnings);
  ASSERT_EQ(t.weights.rows(), 3);
  ASSERT_EQ(t.weights.cols(), 52);
  EXPECT_DOUBLE_EQ(t.times[0], 0);
  EXPECT_NEAR(t.times[1], 1.0 / 60, 1e-12);
  EXPECT_NEAR(t.times[2], 2.5 / 60, 1e-12);  // the fraction is of a frame
  EXPECT_DOUBLE_EQ(weight(t, 0, "jawRight"), 0.1);  // written before JawLeft, read by its name
  EXPECT_DOUBLE_EQ(weight(t, 0, "jawLeft"), 0.2);
  EXPECT_DOUBLE_EQ(weight(t, 2, "jawOpen"), 0.7);
  EXPECT_DOUBLE_EQ(weight(t, 0, "eyeBlink_L"), 1);
  EXPECT_DOUBLE_EQ(weight(t, 1, "eyeBlink_R"), 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("HeadYaw"), std::string::npos) << warnings[0];
  // At 30 fps the timecode's frames are twice as long.
  const WeightTrack slow = read_arkit_csv(d.path / "take.csv", {30}, warnings);
  EXPECT_NEAR(slow.times[2], 2.5 / 30, 1e-12);
}

TEST(ArkitCsv, UnknownColumnsAreNamedAndMissingOnesAreZero) {
  test::TempDir d;
  d.write("few.csv", "Timecode,BlendShapeCount,JawOpen,Smirk\n00:00:00:00.0,2,0.4,0.9\n");
  std::vector<std::string> warnings;
  const WeightTrack t = read_arkit_csv(d.path / "few.csv", {}, warnings);
  EXPECT_DOUBLE_EQ(weight(t, 0, "jawOpen"), 0.4);
  EXPECT_DOUBLE_EQ(weight(t, 0, "mouthSmile_L"), 0);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("Smirk"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("51 ARKit blendshape(s) missing"), std::string::npos) << warnings[1];
}

TEST(ArkitCsv, MalformedFilesAreErrorsNamingTheFileAndLine) {
  test::TempDir d;
  const std::string h = live_link_header() + "\n";
  auto expect = [&](const std::string& name, const std::string& text, const std::string& said) {
    const std::string e = error_of(d, name, text);
    EXPECT_NE(e.find((d.path / name).string()), std::string::npos) << e;
    EXPECT_NE(e.find(said), std::string::npos) << e;
  };
  expect("empty.csv", "", "empty: no header line");
  expect("blank.csv", "\n  \n", "empty: no header line");
  expect("header.csv", "Time,Count,JawOpen\n00:00:00:00.0,1,0.5\n", ":1: the header starts 'Time,Count");
  expect("only.csv", h, ":1: a header and no rows");
  expect("cell.csv", h + row("00:00:00:00.0", 0, 0, 0.5, 0) + "\n" + row("00:00:00:01.0", 0, 0, 0.5, 0) + "x\n",
         ":3: column 63 ('RightEyeRoll'): '0x' is not a number");
  expect("count.csv", h + "00:00:00:00.0,61,0.5\n", ":2: 3 cells, the header has 63");
  expect("time.csv", h + row("00:00:00:00.0", 0, 0, 0, 0) + "\n" + row("00:00:01:00.0", 0, 0, 0, 0) + "\n" + row("00:00:00:30.0", 0, 0, 0, 0) + "\n",
         ":4: timecode 00:00:00:30.0 is before the row above's");
  expect("code.csv", h + row("10.5", 0, 0, 0, 0) + "\n", ":2: timecode '10.5' is not hh:mm:ss:frame.fraction");
  expect("twice.csv", "Timecode,BlendShapeCount,JawOpen,JawOpen\n", ":1: column 'JawOpen' appears twice");
  std::vector<std::string> warnings;
  EXPECT_THROW(read_arkit_csv(d.path / "absent.csv", {}, warnings), std::runtime_error);
}

TEST(ArkitCsv, ResamplingIsLinearBetweenCapturedFrames) {
  WeightTrack t;
  t.names = {"jawOpen"};
  t.times = {0, 0.5, 1};
  t.weights.resize(3, 1);
  t.weights << 0, 0.5, 1;  // a ramp: any fps reads it back exactly
  const WeightTrack r = resample(t, 30);
  ASSERT_EQ(r.weights.rows(), 31);
  for (Eigen::Index f = 0; f < 31; ++f) EXPECT_NEAR(r.weights(f, 0), double(f) / 30, 1e-12) << f;
  // A repeated time (a dropped frame written twice) keeps the later row.
  t.times = {0, 0.5, 0.5, 1};
  t.weights.resize(4, 1);
  t.weights << 0, 0.2, 0.8, 1;
  const WeightTrack s = resample(t, 2);
  ASSERT_EQ(s.weights.rows(), 3);
  EXPECT_DOUBLE_EQ(s.weights(1, 0), 0.8);
  EXPECT_THROW(resample(t, 0), std::invalid_argument);
}

// A Live Link Face take drives a face model's expressions by name through
// face.expression_animation's `performance`: the procedural face (ARKit's
// BrowInnerUp to its browInnerUp_L and _R) and ICT-FaceKit's, resampled to
// the graph's fps.
TEST(ArkitCsv, ATakeDrivesTheProceduralFaceAndIct) {
  test::TempDir d;
  std::string take = live_link_header() + "\n";
  // One second at 60 fps: the jaw opens 0 -> 1, BrowInnerUp (column 45) falls 1 -> 0.
  for (int k = 0; k <= 60; ++k) {
    std::string r = row(k < 60 ? fmt::format("00:00:05:{:02d}.000", k) : std::string("00:00:06:00.000"), 0, 0, k / 60.0, 0);
    std::vector<std::string> cells;
    std::istringstream in(r);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    cells[45] = fmt::format("{}", 1 - k / 60.0);
    take += fmt::format("{}\n", fmt::join(cells, ","));
  }
  d.write("take.csv", take);
  const fs::path ict = test::shared_data() / "ict-facekit-face";
  const bool has_ict = fs::exists(ict / "vertex_indices.json");
  for (const std::string face : {"procedural", "ict"}) {
    if (face == "ict" && !has_ict) continue;
    const std::string model = face == "ict" ? fmt::format("{{type: face.ict, params: {{folder: !path {}, identities: 0}}}}", ict.string())
                                            : "{type: face.procedural, params: {rows: 24}}";
    d.write(face + ".yaml", "nodes:\n  face: " + model +
                                "\n  anim: {type: face.expression_animation, in: {model: face.model}, params: {performance: !path take.csv, fps: 30}}\n"
                                "outputs:\n  model: {from: face.model, file: model.json}\n  expressions: anim.expressions\n");
    const auto r = test::sh("run " + face + ".yaml --out " + face + " --cache c", d.path);
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("31 frames at 30 fps"), std::string::npos) << r.out;
    const auto names = test::read_json(d.path / face / "model.json")["expressions"];
    auto at = [&](const std::string& n) {
      for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == n) return i;
      ADD_FAILURE() << face << " has no " << n;
      return size_t(0);
    };
    size_t frames = 0;
    for (auto& e : fs::directory_iterator(d.path / face / "expressions")) frames += e.path().extension() == ".npy";
    EXPECT_EQ(frames, 31u) << face;
    const NpyArray half = read_npy(d.path / face / "expressions" / "000015.npy");  // 0.5 s
    ASSERT_EQ(half.data.size(), names.size()) << face;
    EXPECT_NEAR(half.data[at("jawOpen")], 0.5, 1e-9) << face;
    EXPECT_NEAR(half.data[at("browInnerUp_L")], 0.5, 1e-9) << face;
    EXPECT_NEAR(half.data[at("browInnerUp_R")], 0.5, 1e-9) << face;
    EXPECT_NEAR(half.data[at("mouthSmile_L")], 0, 1e-12) << face;
  }
  if (!has_ict) GTEST_SKIP() << "ICT-FaceKit not at " << ict << " (see README: Data): the procedural face only";
}
