// The run page (DIR/index.html): what every run writes and `furrow report`
// rewrites, checked as data (report/data.js against run.json and the
// exported files) and as a browser shows it (headless Chromium: loads
// without errors, has its parts, the 3D viewer draws a mesh).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "nodes/stages/mesh_io/gltf_reader.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "run_furrow.h"
#include "test_support.h"

namespace fs = std::filesystem;
using furrow::test::read_json;
using furrow::test::read_text;
using furrow::test::sh;
using furrow::test::TempDir;
using json = nlohmann::json;

namespace {

json page_data(const fs::path& run) {
  std::string js = read_text(run / "report" / "data.js");
  const std::string prefix = "window.FURROW_REPORT = ";
  EXPECT_EQ(js.rfind(prefix, 0), 0u);
  js = js.substr(prefix.size());
  while (!js.empty() && (js.back() == '\n' || js.back() == ';')) js.pop_back();
  return json::parse(js);
}

const json* output_named(const json& data, const std::string& name, const std::string& kind) {
  for (auto& o : data["outputs"])
    if (o["name"] == name && o["kind"] == kind) return &o;
  return nullptr;
}

std::vector<uint8_t> unbase64(const std::string& s) {
  auto v = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    const int d = v(c);
    if (d < 0) continue;  // '=' padding
    acc = acc << 6 | uint32_t(d), bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(uint8_t(acc >> bits & 0xff));
  }
  return out;
}

template <class T>
std::vector<T> array_of(const json& j, const char* key) {
  const auto bytes = unbase64(j[key].get<std::string>());
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

// The object a report/meshes/ID.js hands to furrowMesh(ID, {...}).
json mesh_script(const fs::path& file) {
  const std::string js = read_text(file);
  const auto open = js.find(", {");
  EXPECT_EQ(js.rfind("furrowMesh(", 0), 0u);
  return json::parse(js.substr(open + 2, js.rfind(");") - open - 2));
}

bool have_chromium() { return std::system("command -v chromium > /dev/null 2>&1") == 0; }

// Headless Chromium on a file URL: the DOM after the page's scripts ran, or
// a screenshot. SwiftShader stands in for a GPU, so WebGL works without one.
std::string chromium(const fs::path& work, const std::string& url, const std::string& what) {
  const fs::path profile = work / "chromium-profile", out = work / "chromium.out";
  const std::string cmd = "timeout 120 chromium --headless --no-sandbox --disable-dev-shm-usage --use-angle=swiftshader "
                          "--enable-unsafe-swiftshader --no-first-run --user-data-dir='" + profile.string() +
                          "' --window-size=900,700 --virtual-time-budget=20000 " + what + " '" + url + "' > '" + out.string() +
                          "' 2> '" + (work / "chromium.err").string() + "'";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << read_text(work / "chromium.err");
  return read_text(out);
}

std::string attribute(const std::string& dom, const std::string& name) {
  const auto at = dom.find(name + "=\"");
  if (at == std::string::npos) return "";
  const auto from = at + name.size() + 2;
  return dom.substr(from, dom.find('"', from) - from);
}

}  // namespace

// The tour: a sweep of two variants with foreach nodes and pictures.
class TourPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    furrow::test::copy_tour(dir_->path);
    auto r = sh("run tour.yaml --set size=32 --set frames=10 --out O --cache c -j 2 --quiet", dir_->path);
    run_code_ = r.code;
    run_output_ = r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  // A failure here, not in SetUpTestSuite: gtest reports the tests of a
  // suite whose set-up failed as skipped, which ctest counts as passing.
  void SetUp() override { ASSERT_EQ(run_code_, 0) << run_output_; }
  static inline int run_code_ = -1;
  static fs::path run() { return dir_->path / "O"; }
  static TempDir* dir_;
  static std::string run_output_;
};
TempDir* TourPage::dir_ = nullptr;
std::string TourPage::run_output_;

TEST_F(TourPage, EveryRunWritesItsPageAndSaysWhere) {
  EXPECT_TRUE(fs::exists(run() / "index.html"));
  EXPECT_NE(run_output_.find("run page: "), std::string::npos) << run_output_;
  const std::string html = read_text(run() / "index.html");
  // The graph, laid out by Graphviz, inline; each node links to its row.
  EXPECT_NE(html.find("<svg"), std::string::npos);
  const auto record = read_json(run() / "run.json");
  for (auto& n : record["nodes"]) EXPECT_NE(html.find("#node-" + n["id"].get<std::string>()), std::string::npos) << n["id"];
  for (const char* f : {"report/report.js", "report/viewer.js", "report/report.css", "report/vendor/three.min.js", "report/vendor/OrbitControls.js"})
    EXPECT_TRUE(fs::exists(run() / f)) << f;
  // Nothing from outside the folder: no URL the page would fetch.
  for (const char* f : {"index.html", "report/report.js", "report/viewer.js", "report/data.js"}) {
    const std::string text = read_text(run() / f);
    EXPECT_EQ(text.find("src=\"http"), std::string::npos) << f;
    EXPECT_EQ(text.find("href=\"http"), std::string::npos) << f;
  }
}

TEST_F(TourPage, TheSweepTableHasEveryVariantAndMetric) {
  const json data = page_data(run());
  const json metrics = read_json(run() / "metrics.json");
  ASSERT_TRUE(data["sweep"].is_object());
  ASSERT_EQ(data["sweep"]["rows"].size(), 2u);
  size_t cells = 0;
  for (auto& row : data["sweep"]["rows"])
    for (auto& [name, v] : row["metrics"].items()) {
      const std::string key = name + "@" + row["label"].get<std::string>();
      ASSERT_TRUE(metrics.contains(key)) << key;
      EXPECT_EQ(v.get<double>(), metrics[key].get<double>());
      ++cells;
    }
  EXPECT_EQ(cells, metrics.size()) << "every metrics.json value is in the table";
}

TEST_F(TourPage, EachPictureHasASmallerThumbnail) {
  const json data = page_data(run());
  size_t pictures = 0;
  for (auto& o : data["outputs"]) {
    if (o["kind"] != "pictures") continue;
    for (auto& it : o["items"]) {
      ASSERT_TRUE(it.contains("thumb")) << it;
      const cv::Mat full = cv::imread((run() / it["file"].get<std::string>()).string());
      const cv::Mat thumb = cv::imread((run() / it["thumb"].get<std::string>()).string());
      ASSERT_FALSE(thumb.empty()) << it["thumb"];
      EXPECT_LE(thumb.cols, std::max(full.cols, 360));
      EXPECT_NEAR(double(thumb.rows) / thumb.cols, double(full.rows) / full.cols, 0.05);
      ++pictures;
    }
  }
  EXPECT_GE(pictures, 2u);
}

TEST_F(TourPage, TheTimelineAccountsForEveryComputedFrame) {
  const json record = read_json(run() / "run.json");
  std::map<std::string, size_t> frames_in_bars, bars;
  for (auto& b : record["timeline"]) {
    EXPECT_LE(b["start"].get<double>(), b["end"].get<double>());
    EXPECT_GE(b["worker"].get<int>(), 0);
    EXPECT_LT(b["worker"].get<int>(), 2) << "-j 2: two workers";
    EXPECT_LE(b["end"].get<double>(), record["run"]["seconds"].get<double>() + 0.5);
    ++bars[b["node"]];
    if (b.contains("frames")) frames_in_bars[b["node"]] += b["frames"][2].get<size_t>();
  }
  size_t foreach_nodes = 0;
  for (auto& n : record["nodes"]) {
    const std::string id = n["id"];
    if (n["status"] != "computed") {
      EXPECT_EQ(bars.count(id), 0u) << id << " did not compute here";
      continue;
    }
    EXPECT_GE(bars[id], 1u) << id;
    if (n.contains("frames")) {
      EXPECT_EQ(frames_in_bars[id], n["frames"].get<size_t>() - n["frames_reused"].get<size_t>()) << id;
      ++foreach_nodes;
    }
  }
  EXPECT_GE(foreach_nodes, 2u);
}

TEST_F(TourPage, ReportRewritesTheSamePageFromTheFolder) {
  const std::string before = read_text(run() / "report" / "data.js");
  fs::remove_all(run() / "report");
  fs::remove(run() / "index.html");
  auto r = sh("report O --cache c", dir_->path);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("index.html"), std::string::npos) << r.out;
  EXPECT_EQ(read_text(run() / "report" / "data.js"), before);
  EXPECT_TRUE(fs::exists(run() / "index.html"));
}

TEST(RunPage, ReportOfAFolderThatIsNotARunIsAUsageError) {
  TempDir d;
  fs::create_directories(d.path / "empty");
  auto r = sh("report empty", d.path);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("empty"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run.json"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d.path / "empty" / "index.html"));
}

// The animation at a tiny budget: meshes with wrinkles, a video, training curves.
class AnimationPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!furrow::test::built_with_learning()) return;
    dir_ = new TempDir;
    const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "animate.yaml").string();
    auto r = sh("run " + graph +
                    " --set subjects=2 --set seconds=6 --set model_subjects=6 --set map_size=32 --set vae_epochs=2 --set held_out_subjects=1"
                    " --set wen_epochs=20 --set transition=1 --set hold=1 --set render_width=64 --set render_height=80"
                    " --set target_rows=24 --out O --cache c -j 2 --quiet",
                dir_->path);
    run_code_ = r.code;
    run_output_ = r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  void SetUp() override {
    if (!furrow::test::built_with_learning()) GTEST_SKIP() << "built without libtorch: no animation graph";
    ASSERT_EQ(run_code_, 0) << run_output_;  // here: a failed SetUpTestSuite reads as skipped
  }
  static inline int run_code_ = -1;
  static inline std::string run_output_;
  static fs::path run() { return dir_->path / "O"; }
  static TempDir* dir_;
};
TempDir* AnimationPage::dir_ = nullptr;

// The animation run is made once per process (it takes about 25 s), so the
// checks are two tests: what the page holds, and what a browser makes of it.
namespace {

void mesh_frames_carry_the_exported_shape_its_wrinkle_and_its_coarse_shape(const fs::path& run) {
  const json data = page_data(run);
  const json* o = output_named(data, "target_wrinkled", "meshes");
  ASSERT_NE(o, nullptr);
  ASSERT_GE((*o)["frames"].size(), 2u);
  EXPECT_LE((*o)["frames"].size(), 24u);
  const json& f = (*o)["frames"][1];
  ASSERT_TRUE(f["wrinkle"].get<bool>() && f["coarse"].get<bool>()) << f;
  const json m = mesh_script(run / f["script"].get<std::string>());
  const auto pos = array_of<float>(m, "positions"), coarse = array_of<float>(m, "coarse"), wrinkle = array_of<float>(m, "wrinkle");
  const auto idx = array_of<uint32_t>(m, "indices");
  // The shape is the exported OBJ's.
  const furrow::TriMesh obj = furrow::read_mesh(run / f["file"].get<std::string>());
  ASSERT_EQ(pos.size(), obj.n_vertices() * 3);
  ASSERT_EQ(idx.size(), obj.n_faces() * 3);
  for (auto v : obj.vertices())
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(pos[size_t(v.idx()) * 3 + size_t(k)], obj.point(v)[k], 1e-5);
  for (uint32_t i : idx) ASSERT_LT(i, obj.n_vertices());
  // The wrinkle is the offset from the coarse shape along a normal: never
  // longer than the offset itself, and not nothing.
  double largest = 0;
  for (size_t i = 0; i < wrinkle.size(); ++i) {
    const double dx = pos[3 * i] - coarse[3 * i], dy = pos[3 * i + 1] - coarse[3 * i + 1], dz = pos[3 * i + 2] - coarse[3 * i + 2];
    ASSERT_LE(std::abs(wrinkle[i]), std::sqrt(dx * dx + dy * dy + dz * dz) + 1e-5) << "vertex " << i;
    largest = std::max(largest, double(std::abs(wrinkle[i])));
  }
  EXPECT_GT(largest, 0.0);
  EXPECT_NEAR(m["wrinkle_max"].get<double>(), largest, 1e-6);
}

void training_curves_have_one_row_per_epoch(const fs::path& run) {
  const json data = page_data(run);
  const json* vae = output_named(data, "training_vae", "curves");
  const json* wen = output_named(data, "training_wen", "curves");
  ASSERT_NE(vae, nullptr);
  ASSERT_NE(wen, nullptr);
  EXPECT_EQ((*vae)["table"]["rows"].size(), 2u);  // vae_epochs=2
  EXPECT_EQ((*wen)["table"]["rows"].size(), 20u);
  const json& cols = (*vae)["table"]["columns"];
  EXPECT_EQ(cols[0], "epoch");
  EXPECT_NE(std::find(cols.begin(), cols.end(), "kl"), cols.end());
}

void the_video_is_re_encoded_to_play_inline_frame_for_frame(const fs::path& run) {
  const json data = page_data(run);
  const json* v = output_named(data, "video", "video");
  ASSERT_NE(v, nullptr);
  ASSERT_TRUE(v->contains("src")) << *v;
  cv::VideoCapture a((run / (*v)["file"].get<std::string>()).string()), b((run / (*v)["src"].get<std::string>()).string());
  ASSERT_TRUE(a.isOpened() && b.isOpened());
  cv::Mat fa, fb;
  size_t na = 0, nb = 0;
  while (a.read(fa)) ++na;
  while (b.read(fb)) ++nb;
  EXPECT_GT(na, 1u);
  EXPECT_EQ(nb, na);
}

void chromium_loads_the_page_without_errors_and_finds_its_parts(const fs::path& run) {
  TempDir work;
  const std::string dom = chromium(work.path, "file://" + fs::absolute(run / "index.html").string(), "--dump-dom");
  EXPECT_EQ(attribute(dom, "data-ready"), "1") << dom.substr(0, 2000);
  EXPECT_EQ(attribute(dom, "data-errors"), "0") << dom.substr(0, 4000);
  EXPECT_NE(dom.find("<svg"), std::string::npos) << "graph";
  EXPECT_NE(dom.find("id=\"metrics-table\""), std::string::npos);
  EXPECT_NE(dom.find("id=\"timeline-svg\""), std::string::npos);
  EXPECT_NE(dom.find("src=\"report/thumbs/"), std::string::npos) << "a picture";
  EXPECT_NE(dom.find("<video"), std::string::npos);
  EXPECT_NE(dom.find("<polyline"), std::string::npos) << "a training curve";
}

void the_viewer_draws_a_mesh_in_the_middle_of_the_window(const fs::path& run) {
  TempDir work;
  const std::string url = "file://" + fs::absolute(run / "index.html").string() + "?view=target_wrinkled";
  const std::string dom = chromium(work.path, url, "--dump-dom");
  EXPECT_EQ(attribute(dom, "data-viewer"), "drawn");
  EXPECT_EQ(attribute(dom, "data-errors"), "0");
  chromium(work.path, url, "--screenshot='" + (work.path / "shot.png").string() + "'");
  const cv::Mat shot = cv::imread((work.path / "shot.png").string());
  ASSERT_FALSE(shot.empty());
  // The centre quarter: how much of it is not the viewer's background (#1e2227).
  const cv::Rect centre(shot.cols * 3 / 8, shot.rows * 3 / 8, shot.cols / 4, shot.rows / 4);
  size_t drawn = 0, total = 0;
  for (int y = centre.y; y < centre.y + centre.height; ++y)
    for (int x = centre.x; x < centre.x + centre.width; ++x, ++total) {
      const cv::Vec3b p = shot.at<cv::Vec3b>(y, x);  // BGR
      drawn += std::abs(p[0] - 0x27) + std::abs(p[1] - 0x22) + std::abs(p[2] - 0x1e) > 40;
    }
  EXPECT_GT(double(drawn) / double(total), 0.5) << "the centre of the screenshot is mostly background";
  // Its view buttons turn it to another side: one "next side" looks from -y
  // (a z-up scan's front), a roll keeps the direction.
  const std::string turned = chromium(work.path, url + "&turns=side,roll", "--dump-dom");
  EXPECT_EQ(attribute(turned, "data-errors"), "0");
  EXPECT_EQ(attribute(turned, "data-viewer-view"), "0,-1,0") << turned.substr(0, 2000);
  EXPECT_NE(turned.find("id=\"viewer-roll\""), std::string::npos);
  if (const char* keep = std::getenv("FURROW_KEEP_SCREENSHOT")) fs::copy_file(work.path / "shot.png", keep, fs::copy_options::overwrite_existing);
}

// The exported GLB (animate.yaml's target_wrinkled.glb) plays with its clip
// in the viewer (GLTFLoader, AnimationMixer): stopped at the first and the
// last keyframe, the face is drawn both times and not the same.
void the_viewer_plays_the_exported_glb_and_its_frames_differ(const fs::path& run) {
  const json data = page_data(run);
  const json* o = output_named(data, "target_wrinkled_glb", "gltf");
  ASSERT_NE(o, nullptr);
  ASSERT_TRUE(o->contains("script")) << *o;
  const furrow::GltfScene glb = furrow::read_gltf(run / (*o)["file"].get<std::string>());
  ASSERT_EQ(glb.clips.size(), 1u);
  const double end = glb.clips[0].times.back();
  ASSERT_GT(end, 0);
  TempDir work;
  std::vector<cv::Mat> shots;
  for (const double t : {0.0, end}) {
    const std::string url = "file://" + fs::absolute(run / "index.html").string() + "?play=target_wrinkled_glb&t=" + fmt::format("{}", t);
    const std::string dom = chromium(work.path, url, "--dump-dom");
    EXPECT_EQ(attribute(dom, "data-viewer"), "drawn") << dom.substr(0, 3000);
    EXPECT_EQ(attribute(dom, "data-errors"), "0") << dom.substr(0, 3000);
    EXPECT_NEAR(std::stod("0" + attribute(dom, "data-viewer-time")), t, 1e-3);
    const fs::path png = work.path / fmt::format("t{}.png", shots.size());
    chromium(work.path, url, "--screenshot='" + png.string() + "'");
    shots.push_back(cv::imread(png.string()));
    ASSERT_FALSE(shots.back().empty());
  }
  ASSERT_EQ(shots[0].size(), shots[1].size());
  cv::Mat diff;
  cv::absdiff(shots[0], shots[1], diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  const int changed = cv::countNonZero(diff > 24);
  EXPECT_GT(changed, 200) << "the first and last keyframes look the same";
  size_t face = 0;  // pixels that are not the viewer's background, in the first
  for (int y = 0; y < shots[0].rows; ++y)
    for (int x = 0; x < shots[0].cols; ++x) {
      const cv::Vec3b p = shots[0].at<cv::Vec3b>(y, x);
      face += std::abs(p[0] - 0x27) + std::abs(p[1] - 0x22) + std::abs(p[2] - 0x1e) > 40;
    }
  EXPECT_GT(face, size_t(shots[0].total() / 20)) << "the face is not drawn";
}

}  // namespace

TEST_F(AnimationPage, ThePageHoldsTheMeshesCurvesAndVideoOfTheRun) {
  mesh_frames_carry_the_exported_shape_its_wrinkle_and_its_coarse_shape(run());
  training_curves_have_one_row_per_epoch(run());
  the_video_is_re_encoded_to_play_inline_frame_for_frame(run());
}

TEST_F(AnimationPage, ChromiumShowsThePageWithoutErrorsAndTheViewerDrawsAMesh) {
  if (!have_chromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium; make deps installs it)";
  chromium_loads_the_page_without_errors_and_finds_its_parts(run());
  the_viewer_draws_a_mesh_in_the_middle_of_the_window(run());
}

TEST_F(AnimationPage, ChromiumPlaysTheExportedGlbWithItsClip) {
  if (!have_chromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium; make deps installs it)";
  the_viewer_plays_the_exported_glb_and_its_frames_differ(run());
}

// furrow pick on a bundled face (the procedural one, written as an OBJ): in
// headless Chromium, scripted clicks where five known vertices are drawn
// (the outer eye corners, the nose tip, the mouth corners: what the
// pipeline needs) go through the page's own mouse handlers; the CSV the
// page saves holds exactly those file vertices (-1 elsewhere), and a run
// given it (lib/target_mesh.yaml's target_landmarks_file) takes them as its
// landmarks and finds the rest; that run's page links a picking page for
// its mesh, started from the landmarks it used.
TEST(PickPage, ClicksOnKnownVerticesWriteTheCsvARunTakes) {
  if (!have_chromium()) GTEST_SKIP() << "chromium is not installed (Debian package chromium; make deps installs it)";
  TempDir d;
  d.write("face.yaml", R"(nodes:
  face: {type: face.procedural, params: {rows: 60}}
  neutral: {type: face.instance, in: {model: face.model}}
outputs:
  neutral: {from: neutral.mesh, file: face.obj}
  model: {from: face.model, file: model.json}
)");
  auto made = sh("run face.yaml --out F --cache c --quiet", d.path);
  ASSERT_EQ(made.code, 0) << made.out;
  const json model = read_json(d.path / "F" / "model.json");
  std::map<int, int> clicks;  // landmark -> file vertex
  std::string script;
  for (int k : {36, 45, 30, 48, 54}) {
    clicks[k] = model["landmarks"][size_t(k)].get<int>();
    script += (script.empty() ? "" : ",") + std::to_string(k) + ":" + std::to_string(clicks[k]);
  }
  auto pick = sh("pick F/face.obj --out P", d.path);
  ASSERT_EQ(pick.code, 0) << pick.out;
  ASSERT_TRUE(fs::exists(d.path / "P" / "pick.html"));
  TempDir work;
  const std::string dom =
      chromium(work.path, "file://" + fs::absolute(d.path / "P" / "pick.html").string() + "?script=" + script + "&finish=1", "--dump-dom");
  EXPECT_EQ(attribute(dom, "data-done"), "1") << dom.substr(0, 3000);
  EXPECT_EQ(attribute(dom, "data-clicks"), "5");
  const auto at = dom.find("<div id=\"csv\">");
  ASSERT_NE(at, std::string::npos) << dom.substr(0, 3000);
  const std::string csv = dom.substr(at + 14, dom.find("</div>", at) - at - 14);
  std::istringstream in(csv);
  std::vector<long> saved;
  for (std::string w; in >> w;) saved.push_back(std::stol(w));
  ASSERT_EQ(saved.size(), 68u) << csv;
  for (int k = 0; k < 68; ++k) EXPECT_EQ(saved[size_t(k)], clicks.count(k) ? clicks[k] : -1) << "landmark " << k;
  d.write("target_landmarks.csv", csv);
  d.write("target.yaml", "vars:\n  target_mesh: !path F/face.obj\ninclude:\n  t:\n    file: " +
                             (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "target_mesh.yaml").string() +
                             "\n    vars: {rows: 40, target_landmarks_file: target_landmarks.csv}\n"
                             "outputs:\n  landmarks: {from: t.landmarks.landmarks, file: target_landmarks.csv}\n"
                             "  landmark_metrics: {from: t.landmarks.metrics, file: landmark_metrics.json}\n");
  auto run = sh("run target.yaml --out T --cache c", d.path);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(read_json(d.path / "T" / "landmark_metrics.json")["landmarks_given"].get<double>(), 5);
  std::istringstream used(read_text(d.path / "T" / "target_landmarks.csv"));
  std::vector<long> taken;
  for (std::string w; used >> w;) taken.push_back(std::stol(w));
  ASSERT_EQ(taken.size(), 68u);
  for (const auto& [k, v] : clicks) EXPECT_EQ(taken[size_t(k)], v) << "landmark " << k;
  EXPECT_GT(std::count_if(taken.begin(), taken.end(), [](long v) { return v >= 0; }), 50) << "the rest found from the five";
  // The run's page links a picking page for its mesh, started from the landmarks the run used.
  ASSERT_TRUE(fs::exists(d.path / "T" / "pick.html"));
  const std::string mesh_js = read_text(d.path / "T" / "pick" / "mesh.js");
  const json page_data = json::parse(mesh_js.substr(11, mesh_js.rfind(");") - 11));  // furrowPick(...);
  int shown = 0;
  for (const auto& v : page_data["landmarks"]) shown += v.get<int>() >= 0;
  EXPECT_EQ(shown, std::count_if(taken.begin(), taken.end(), [](long v) { return v >= 0; }));
  EXPECT_NE(read_text(d.path / "T" / "report" / "data.js").find("\"pick\":{"), std::string::npos);
  // The page looks at the face whichever way the mesh faces, where the
  // landmarks given with it span one: the same face turned z-up (looking
  // along -y, as scans often are) opens looking along -y with the five
  // given, from +z without.
  std::istringstream obj(read_text(d.path / "F" / "face.obj"));
  std::string turned;
  for (std::string line; std::getline(obj, line);) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x = 0, y = 0, z = 0;
      v >> x >> y >> z;
      line = fmt::format("v {} {} {}", x, -z, y);
    }
    turned += line + "\n";
  }
  d.write("turned.obj", turned);
  auto view_of = [&](const std::string& args) {
    auto r = sh("pick turned.obj --out " + args, d.path);
    EXPECT_EQ(r.code, 0) << r.out;
    const std::string page = fs::absolute(d.path / args.substr(0, args.find(' ')) / "pick.html").string();
    std::istringstream view(attribute(chromium(work.path, "file://" + page, "--dump-dom"), "data-view"));
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    char comma = 0;
    view >> dir.x() >> comma >> dir.y() >> comma >> dir.z();
    return dir;
  };
  const Eigen::Vector3d given_view = view_of("P_given --landmarks target_landmarks.csv");
  EXPECT_GT(given_view.dot(Eigen::Vector3d(0, -1, 0)), 0.95) << given_view.transpose();
  const Eigen::Vector3d bare_view = view_of("P_bare");
  EXPECT_GT(bare_view.dot(Eigen::Vector3d(0, 0, 1)), 0.999) << bare_view.transpose();
}
