// The furrow command as a user runs it: exit codes, run folders, plugins,
// two processes on one cache, and Ctrl-C followed by a resumed run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "base/io/image_codec.h"
#include "run_furrow.h"
#include "test_support.h"

using furrow::test::read_json;
using furrow::test::Result;
using furrow::test::sh;
using furrow::test::TempDir;
using furrow::test::copy_tour;
namespace fs = std::filesystem;

namespace {

std::string test_plugin() { return std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"; }

}  // namespace

TEST(Cli, TourRunsThenRerunsFullyCached) {
  TempDir d;
  copy_tour(d.path);
  auto a = sh("run tour.yaml --out A --cache c -j 2", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  auto b = sh("run tour.yaml --out B --cache c -j 2", d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  auto ra = read_json(d.path / "A" / "run.json"), rb = read_json(d.path / "B" / "run.json");
  ASSERT_GT(rb["nodes"].size(), 5u);
  for (auto& n : rb["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
  for (auto& n : ra["nodes"]) EXPECT_EQ(n["status"], "computed") << n["id"];
  EXPECT_EQ(read_json(d.path / "A" / "metrics.json"), read_json(d.path / "B" / "metrics.json"));
  EXPECT_TRUE(fs::exists(d.path / "A" / "smooth.sigma=1.0" / "summary.provenance.json"));
  EXPECT_TRUE(fs::exists(d.path / "A" / "smooth.sigma=4.0" / "detail" / "000003.png"));
  EXPECT_EQ(ra["graph"]["hash"], rb["graph"]["hash"]);
  EXPECT_TRUE(ra["libraries"].contains("oneTBB"));
  EXPECT_NE(b.out.find("cached"), std::string::npos);  // the summary table
}

// furrow diff on two runs of the tour, the second with one var changed: it
// names the var, the node given the other param (the noise's seed) apart
// from the nodes below it, the outputs and metrics that changed, and writes
// a page with both runs' pictures side by side; a run against itself is the
// same; a folder that is not a run is a usage error naming it.
TEST(Cli, DiffNamesTheChangedVarTheNodeItReachesAndTheNodesBelow) {
  TempDir d;
  copy_tour(d.path);
  ASSERT_EQ(sh("run tour.yaml --out A --cache c -j 2 --set frames=6 --quiet", d.path).code, 0);
  ASSERT_EQ(sh("run tour.yaml --out B --cache c -j 2 --set frames=6 --set seed=8 --quiet", d.path).code, 0);
  const auto r = sh("diff A B", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("vars:\n  seed: 7 -> 8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--set:\n  seed=8: only in B\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nodes given other params (1):\n  gen/noise (map.noise).seed: 7 -> 8\n"), std::string::npos) << r.out;
  for (const char* below : {"  smooth@smooth.sigma=1.0 (map.blur)", "  detail@smooth.sigma=4.0 (map.diff)", "  detail_stats@smooth.sigma=1.0 (map.stats)",
                            "  summary@smooth.sigma=4.0 (metrics.gather)"})
    EXPECT_NE(r.out.find(below), std::string::npos) << below << "\n" << r.out;
  EXPECT_EQ(r.out.find("gen/times"), std::string::npos) << "an unchanged node listed\n" << r.out;
  EXPECT_NE(r.out.find("metrics that changed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  detail_max_max@smooth.sigma=1.0 "), std::string::npos) << r.out;
  const std::string page = furrow::test::read_text(d.path / "A_vs_B" / "index.html");
  EXPECT_NE(page.find("<img src=\"../A/smooth.sigma=1.0/detail/000000.png\">"), std::string::npos) << page.substr(0, 3000);
  EXPECT_NE(page.find("<img src=\"../B/smooth.sigma=1.0/detail/000000.png\">"), std::string::npos);
  EXPECT_NE(sh("diff A A --out AA", d.path).out.find("the runs are the same"), std::string::npos);
  const auto bad = sh("diff A nowhere", d.path);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("nowhere: no run.json there: not a run folder"), std::string::npos) << bad.out;
}

// The reuse the graphs claim: transfer.yaml, animate.yaml and
// examples/mesh_target.yaml learn what graphs/demo.yaml learns (their
// headers: after `make demo` its models are reused). At their defaults the
// VAE's and the WEN's cache keys are the demo's, so none of them trains.
TEST(Cli, TheTransferGraphsLearnWhatTheDemoLearnsAtTheirDefaults) {
  TempDir d;
  const fs::path graphs = fs::path(FURROW_SOURCE_DIR) / "graphs";
  auto learning_keys = [&](const std::string& graph) {
    const auto r = sh("explain --keys --cache c " + (graphs / graph).string(), d.path);
    EXPECT_EQ(r.code, 0) << graph << "\n" << r.out;
    std::map<std::string, std::string> keys;  // vae, wen -> key
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string key, id;
      words >> key >> id;
      for (const char* net : {"vae", "wen"}) {
        const std::string tail = std::string("learn/") + net;  // "learn/vae" at the top, "stills/learn/vae" in an include
        if (id == tail || (id.size() > tail.size() && id.compare(id.size() - tail.size() - 1, tail.size() + 1, "/" + tail) == 0))
          keys[net] = key;
      }
    }
    EXPECT_EQ(keys.size(), 2u) << graph << "\n" << r.out.substr(0, 2000);
    return keys;
  };
  // graphs/paper/sec6.yaml: Table 1's learning and section 6's, at the
  // paper's settings, are one computation (the plan keeps one node per key:
  // no learning node of section6/ is left).
  const auto sec6 = sh("explain --keys --cache c " + (graphs / "paper" / "sec6.yaml").string(), d.path);
  ASSERT_EQ(sec6.code, 0) << sec6.out;
  EXPECT_NE(sec6.out.find(" table1/learn/vae "), std::string::npos) << sec6.out.substr(0, 2000);
  EXPECT_NE(sec6.out.find(" section6/stills/maps "), std::string::npos) << sec6.out.substr(0, 2000);
  EXPECT_EQ(sec6.out.find("section6/stills/learn/"), std::string::npos) << sec6.out.substr(0, 2000);
  const auto demo = learning_keys("demo.yaml");
  // graphs/paper/table1.yaml's edge variant is the demo's learning; only its L1 variant trains.
  const auto table1 = sh("explain --keys --cache c " + (graphs / "paper" / "table1.yaml").string(), d.path);
  ASSERT_EQ(table1.code, 0) << table1.out;
  EXPECT_NE(table1.out.find(demo.at("vae") + "  table/learn/vae@loss=edge "), std::string::npos) << table1.out.substr(0, 3000);
  EXPECT_NE(table1.out.find(demo.at("wen") + "  table/learn/wen@loss=edge "), std::string::npos) << table1.out.substr(0, 3000);
  EXPECT_EQ(table1.out.find(demo.at("vae") + "  table/learn/vae@loss=l1 "), std::string::npos);
  for (const char* g : {"train.yaml", "transfer.yaml", "animate.yaml", "examples/mesh_target.yaml", "paper/fig09.yaml", "paper/fig10.yaml",
                        "paper/fig13.yaml", "paper/fig14.yaml", "paper/fig17.yaml"})
    EXPECT_EQ(learning_keys(g), demo) << g;
}

// graphs/paper/fig05.yaml (7 s): on the sparse target and on the dense one
// (30,587 vertices) the extended scheme (Eq. 11) is closer to the truth
// than the original for each of the six expressions, both on the graph's
// registration (landmarks at 0.3, 6 updates a stiffness: the header says
// why); the figure stays at its measured values.
TEST(Cli, PaperFig05ExtendedAgainstTheOriginalOnASparseAndADenseTarget) {
  TempDir d;
  const auto r = sh("run " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / "paper" / "fig05.yaml").string() + " --out F --cache c --quiet", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "F" / "metrics.json");
  auto value = [&](const std::string& scheme, const std::string& what, int rows) {
    const std::string k = fmt::format("{}_dt_expression_relative_{}@target_rows={}", scheme, what, rows);
    EXPECT_TRUE(m.contains(k)) << k;
    return m.contains(k) ? m[k].get<double>() : 0.0;
  };
  for (int rows : {40, 240})
    for (int e = 0; e < 6; ++e) {
      const std::string frame = fmt::format("{:03d}", e);
      EXPECT_LT(value("extended", frame, rows), value("original", frame, rows)) << "expression " << e << ", " << rows << " rows";
    }
  // Measured when the graph was made (2026-12-24).
  EXPECT_NEAR(value("extended", "mean", 40), 0.0480, 0.002);
  EXPECT_NEAR(value("original", "mean", 40), 0.1285, 0.002);
  EXPECT_NEAR(value("extended", "mean", 240), 0.0322, 0.002);
  EXPECT_NEAR(value("original", "mean", 240), 0.0431, 0.002);
}

// graphs/paper/fig09.yaml on a tiny budget: with a registration per frame
// Eq. 14 flickers and Eq. 15 damps it by its closed form's factor,
// (1 - a) / sqrt(1 + a) with a = lambda / (1 + lambda): 0.41 at the graph's
// lambda 1, 0.77 at the paper's 0.2; with one registration for all frames
// the jitter is far smaller.
TEST(Cli, PaperFig09Eq15DampsTheFlickerOfAPerFrameRegistration) {
  FURROW_SKIP_WITHOUT_LEARNING();
  TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "paper" / "fig09.yaml").string();
  const std::string sets = " --cache c -j 2 --quiet --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32"
                           " --set held_out_subjects=1 --set vae_epochs=2 --set wen_epochs=2 --set transition=2 --set hold=2"
                           " --set target_rows=24 --set render_width=64 --set render_height=80";
  auto ratio = [&](const std::string& out, const std::string& more) {
    const auto r = sh("run " + graph + " --out " + out + sets + more, d.path);
    EXPECT_EQ(r.code, 0) << r.out;
    return read_json(d.path / out / "metrics.json");
  };
  const auto strong = ratio("A", "");  // the graph's lambda 1
  EXPECT_LE(strong["jitter_ratio"].get<double>(), 0.5) << strong;
  const auto paper = ratio("B", " --set lambda=0.2");
  EXPECT_GT(paper["jitter_ratio"].get<double>(), 0.6) << paper;
  EXPECT_LT(paper["jitter_ratio"].get<double>(), 0.9) << paper;
  EXPECT_EQ(strong["temporal_jitter_eq14"], paper["temporal_jitter_eq14"]);  // Eq. 14 is the same run
  const auto still = ratio("C", " --set registration_jitter=0");
  EXPECT_LT(still["temporal_jitter_eq14"].get<double>(), 0.5 * paper["temporal_jitter_eq14"].get<double>()) << still << paper;
  EXPECT_TRUE(fs::exists(d.path / "A" / "two_frames.png"));
  EXPECT_TRUE(fs::exists(d.path / "A" / "video.avi"));
  EXPECT_TRUE(fs::exists(d.path / "A" / "flicker.png"));  // each frame's change: Eq. 14 | Eq. 15
  EXPECT_TRUE(fs::exists(d.path / "A" / "flicker.avi"));
  // mesh.frame_change measures from the frames what the transfer measured while making them.
  EXPECT_NEAR(strong["eq14_change_rms"].get<double>(), strong["temporal_jitter_eq14"].get<double>(),
              1e-9 * strong["temporal_jitter_eq14"].get<double>()) << strong;
  EXPECT_NEAR(strong["eq15_change_rms"].get<double>(), strong["temporal_jitter_eq15"].get<double>(),
              1e-9 * strong["temporal_jitter_eq15"].get<double>()) << strong;
}

// graphs/paper/fig17.yaml on a tiny budget: per region and expression, and
// what the transfer puts where the reference has no wrinkles, beside the
// reference's own there. The transfer's broad part outside is the
// reference's (its low frequencies are kept); Eq. 14 alone adds its offset; and
// map.static_skin keeps the neutral's map where the coarse face does not deform.
TEST(Cli, PaperFig17PutsNoOffsetOutsideTheReferencesWrinklesAndKeepsStaticSkinStatic) {
  FURROW_SKIP_WITHOUT_LEARNING();
  TempDir d;
  const std::string run = "run " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / "paper" / "fig17.yaml").string() +
                          " --cache c -j 2 --quiet --set subjects=3 --set seconds=1.5 --set map_size=32"
                          " --set held_out_subjects=1 --set vae_epochs=2 --set wen_epochs=2";  // the graph's 64-row target: on
  // a coarser one (30 rows) the truth's vertices are too far apart to tell an offset from fine wrinkles they alias; its
  // 40 model subjects: a bilinear model of 5 fits every face with strain everywhere (static skin then keeps 3% of a neutral)
  const auto r = sh(run + " --out F", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto plain = sh(run + " --out P --set wrinkles/transfer.reference_low_frequencies=0", d.path);
  ASSERT_EQ(plain.code, 0) << plain.out;
  const auto m = read_json(d.path / "F" / "metrics.json"), p = read_json(d.path / "P" / "metrics.json");
  double kept_sum = 0, plain_sum = 0;
  for (int f = 1; f <= 4; ++f) {
    const std::string n = fmt::format("{:03d}", f);
    const double offset = m["outside_offset_ratio_" + n].get<double>(), own = m["inside_from_outside_offset_ratio_" + n].get<double>();
    EXPECT_LT(offset, 1.5 * own + 0.01) << n << "\n" << m;
    EXPECT_GT(m["outside_ratio_" + n].get<double>(), 0) << n;
    kept_sum += offset, plain_sum += p["outside_offset_ratio_" + n].get<double>();
  }
  EXPECT_LT(kept_sum, plain_sum) << m << "\n" << p;
  EXPECT_TRUE(m.contains("kept_forehead")) << m;
  EXPECT_TRUE(fs::exists(d.path / "F" / "regions.csv"));
  // Static skin (the coarse faces' strain decides it, whatever the learning's
  // budget): each expression keeps the neutral's map over part of the face,
  // its own over the rest, and less of the neutral's than the neutral first
  // frame (whose fit deforms the face a little) does.
  for (int f = 1; f <= 4; ++f) {
    const double share = m[fmt::format("static_share_{:03d}", f)].get<double>();
    EXPECT_GT(share, 0.05) << f << "\n" << m;
    EXPECT_LT(share, m["static_share_000"].get<double>()) << f << "\n" << m;
  }
  EXPECT_TRUE(fs::exists(d.path / "F" / "change.png"));
}

// graphs/paper/fig13.yaml on a tiny budget: variants of one expression's
// wrinkles, drawn by the WEN and transferred onto the target: the first (no
// noise) is the reference for the spread, the others differ from it.
TEST(Cli, PaperFig13GivesTheTargetVariantsOfItsWrinkles) {
  FURROW_SKIP_WITHOUT_LEARNING();
  TempDir d;
  const auto r = sh("run " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / "paper" / "fig13.yaml").string() +
                        " --out F --cache c -j 2 --quiet --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32"
                        " --set held_out_subjects=1 --set vae_epochs=2 --set wen_epochs=2 --set target_rows=30 --set variants=3 --set sigma=1",
                    d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "F" / "metrics.json");
  EXPECT_EQ(m["variant_frames"], 3);
  EXPECT_EQ(m["variant_rms_000"], 0);
  EXPECT_GT(m["variant_rms_001"].get<double>(), 0) << m;
  EXPECT_GT(m["variant_rms_002"].get<double>(), 0) << m;
  EXPECT_NE(m["variant_rms_001"], m["variant_rms_002"]);
  EXPECT_TRUE(fs::exists(d.path / "F" / "renders_target_variants.png"));
}

TEST(Cli, UnknownNodeTypeInTourFailsValidationWithFileAndLine) {
  TempDir d;
  copy_tour(d.path);
  auto text = furrow::test::read_text(d.path / "tour.yaml");
  auto pos = text.find("\nnodes:\n") + 8;
  text.insert(pos, "  mystery:\n    type: map.blurr\n");
  std::ofstream(d.path / "tour.yaml") << text;
  int line = 1 + int(std::count(text.begin(), text.begin() + long(pos), '\n'));
  auto r = sh("validate tour.yaml", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("tour.yaml:" + std::to_string(line) + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean 'map.blur'"), std::string::npos) << r.out;
}

// Every enumeration is a choice the loader checks: a typo fails validation
// with the file, line and the allowed values, before anything runs.
TEST(Cli, EnumerationTyposFailValidationWithFileAndLine) {
  TempDir d;
  const std::vector<std::pair<std::string, std::string>> typos = {
      {"  sub: {type: mesh.subdivide, in: {mesh: ref_n.mesh}, params: {rule: maxx}}\n", "'maxx' is not one of: max, all"},
      {"  cap: {type: capture.synthesize, in: {model: ref.model, identities: ids.identities}, params: {protocol: sesion}}\n"
       "  ids: {type: face.subjects, in: {model: ref.model}}\n",
       "'sesion' is not one of: session, random"},
      {"  fits: {type: metrics.gather, in: {frames: none.frames}, params: {stats: [mean, meen]}}\n"
       "  none: {type: seq.range}\n",
       "'meen' is not one of: mean, sd, min, max, median, rms"},
      {"  dt: {type: transfer.expression, in: {reference: ref_n.mesh, target_neutral: ref_n.mesh, target_expression: ref_n.mesh},"
       " params: {scheme: extnded}}\n",
       "'extnded' is not one of"},
  };
  for (const auto& [node, message] : typos) {
    d.write("g.yaml", "nodes:\n  ref: {type: face.procedural, params: {rows: 30}}\n  ref_n: {type: face.instance, in: {model: ref.model}}\n" + node);
    auto r = sh("validate g.yaml", d.path);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("g.yaml:4:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << r.out;
  }
}

TEST(Cli, ExitCodesForFailureAndUsage) {
  TempDir d;
  d.write("fail.yaml", "nodes:\n  bad: {type: test.fail}\n");
  auto r = sh("run fail.yaml --out o --cache c --plugin " + test_plugin(), d.path);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("node 'bad' (test.fail) failed: deliberate failure"), std::string::npos) << r.out;
  EXPECT_EQ(read_json(d.path / "o" / "run.json")["nodes"][0]["status"], "failed");
  EXPECT_EQ(sh("run missing.yaml", d.path).code, 2);
  EXPECT_EQ(sh("frobnicate", d.path).code, 2);
  EXPECT_EQ(sh("--help", d.path).code, 0);
}

TEST(Cli, PluginsGoodAndBad) {
  TempDir d;
  auto good = sh("nodes --plugin " + test_plugin(), d.path);
  EXPECT_EQ(good.code, 0);
  EXPECT_NE(good.out.find("test.sleep"), std::string::npos);
  EXPECT_NE(good.out.find("map.blur"), std::string::npos);  // the default plugin folder
  auto desc = sh("describe map.blur", d.path);
  EXPECT_EQ(desc.code, 0);
  EXPECT_NE(desc.out.find("mapops.so"), std::string::npos) << desc.out;
  EXPECT_NE(desc.out.find("sigma"), std::string::npos);
  // Refused from the file's mark: the libraries' constructors never run
  // (each would leave the file ran.txt), for nodes, validate and run alike.
  for (const std::string cmd : {"nodes", "validate g.yaml", "run g.yaml --cache c"}) {
    d.write("g.yaml", "nodes:\n  n: {type: map.noise, params: {size: 8}}\n");
    const std::string env = "FURROW_TEST_CONSTRUCTOR_RAN=" + (d.path / "ran.txt").string() + " ";
    // The command on `lib`, as sh() runs it but with the constructors' file named.
    auto refused = [&](const std::string& lib) {
      const std::string args = cmd + " --plugin " + FURROW_TEST_PLUGINS + "/" + lib;
      const int rc = std::system(("cd '" + d.path.string() + "' && " + env + FURROW_BIN + " " + args + " > out.log 2>&1").c_str());
      return Result{WEXITSTATUS(rc), furrow::test::read_text(d.path / "out.log")};
    };
    auto abi = refused("furrow_wrong_abi.so");
    EXPECT_EQ(abi.code, 2) << cmd;
    EXPECT_NE(abi.out.find("built for engine ABI 999"), std::string::npos) << abi.out;
    auto notp = refused("furrow_not_a_plugin.so");
    EXPECT_EQ(notp.code, 2) << cmd;
    EXPECT_NE(notp.out.find("is not a Furrow plugin: it has no Furrow plugin mark"), std::string::npos) << notp.out;
    EXPECT_FALSE(fs::exists(d.path / "ran.txt")) << cmd << ": a refused library's constructor ran";
  }
  d.write("junk.so", "not an ELF file");
  auto junk = sh("nodes --plugin junk.so", d.path);
  EXPECT_EQ(junk.code, 2);
  EXPECT_NE(junk.out.find("is not a Furrow plugin: not an ELF file"), std::string::npos) << junk.out;
  EXPECT_EQ(sh("describe test.square", d.path).code, 2);  // not loaded without the plugin...
  std::string cmd = "FURROW_PLUGIN_PATH=" + std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so";
  int rc = std::system(("cd '" + d.path.string() + "' && " + cmd + " " + FURROW_BIN + " describe test.square > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0);  // ...and loaded through FURROW_PLUGIN_PATH
}

TEST(Cli, TwoProcessesShareOneCache) {
  TempDir d;
  d.write("g.yaml", R"(nodes:
  t: {type: seq.range, params: {count: 40, step: 0.05}}
  n: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 64}}
  s: {type: map.stats, foreach: map, in: {map: n.map}}
  g: {type: metrics.gather, in: {frames: s.metrics}}
outputs:
  summary: g.metrics
)");
  std::string base = "cd '" + d.path.string() + "' && " + FURROW_BIN + " run g.yaml --cache shared -q -j 1 --out ";
  std::string cmd = "(" + base + "A > a.log 2>&1; echo $? > a.rc) & (" + base + "B > b.log 2>&1; echo $? > b.rc) & wait";
  ASSERT_EQ(std::system(("bash -c \"" + cmd + "\"").c_str()), 0);
  EXPECT_EQ(furrow::test::read_text(d.path / "a.rc"), "0\n") << furrow::test::read_text(d.path / "a.log");
  EXPECT_EQ(furrow::test::read_text(d.path / "b.rc"), "0\n") << furrow::test::read_text(d.path / "b.log");
  EXPECT_EQ(read_json(d.path / "A" / "metrics.json"), read_json(d.path / "B" / "metrics.json"));
  auto again = sh("run g.yaml --cache shared --out C", d.path);
  EXPECT_EQ(again.code, 0);
  {
    // Held: a range-for over a temporary's member would read freed memory.
    const auto record = read_json(d.path / "C" / "run.json");
    for (auto& n : record["nodes"]) EXPECT_EQ(n["status"], "cached");
  }
}

// metrics.gather's per_frame gives each frame's value beside the summary;
// image.caption writes a frame's metrics under its picture; and
// render.face_regions draws the regions with a legend beside the face.
TEST(Cli, PerFrameMetricsCaptionsAndTheFaceRegionsPicture) {
  TempDir d;
  d.write("g.yaml", R"(nodes:
  t: {type: seq.range, params: {count: 3, step: 0.5}}
  n: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 32}}
  s: {type: map.stats, foreach: map, in: {map: n.map}}
  g: {type: metrics.gather, in: {frames: s.metrics}, params: {stats: [max], per_frame: true}}
  face: {type: face.procedural, params: {rows: 40}}
  neutral: {type: face.instance, in: {model: face.model}}
  regions: {type: render.face_regions, in: {mesh: neutral.mesh, model: face.model}, params: {width: 128, height: 160}}
  captioned: {type: image.caption, in: {image: regions.image, metrics: g.metrics}, params: {text: "largest {mean_max:.3f}"}}
outputs:
  summary: g.metrics
  regions: {from: regions.image, file: regions.png}
  captioned: {from: captioned.image, file: captioned.png}
)");
  auto r = sh("run g.yaml --out A --cache c", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  double largest = -1e300;
  for (const char* k : {"mean_000", "mean_001", "mean_002"}) {
    ASSERT_TRUE(m.contains(k)) << m;
    largest = std::max(largest, m[k].get<double>());
  }
  EXPECT_DOUBLE_EQ(m["mean_max"].get<double>(), largest);
  EXPECT_FALSE(m.contains("mean_003"));
  const furrow::DecodedImage regions = furrow::read_image_file(d.path / "A" / "regions.png");
  EXPECT_EQ(regions.height, 160);
  EXPECT_GT(regions.width, 128 + 60);  // the legend beside the face
  const furrow::DecodedImage captioned = furrow::read_image_file(d.path / "A" / "captioned.png");
  EXPECT_EQ(captioned.width, regions.width);
  EXPECT_GT(captioned.height, regions.height + 10);  // the caption's strip
  d.write("bad.yaml", furrow::test::read_text(d.path / "g.yaml").replace(furrow::test::read_text(d.path / "g.yaml").find("{mean_max"), 9, "{maen_max"));
  auto bad = sh("run bad.yaml --out B --cache c", d.path);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("no value 'maen_max'"), std::string::npos) << bad.out;
}

// metrics.auroc against the pairwise count done here from the same frames'
// values (gathered per frame), its shares above a threshold, the identical
// sets' 0.5; metrics.largest the largest of the names it is given; a score
// a frame lacks is an error naming the port and the frame.
TEST(Cli, AurocCountsThePairsAndLargestTakesTheLargest) {
  TempDir d;
  d.write("g.yaml", R"(nodes:
  low: {type: seq.range, params: {count: 6, step: 0.37}}
  high: {type: seq.range, params: {count: 5, start: 1.3, step: 0.41}}
  low_maps: {type: map.noise, foreach: z, in: {z: low.values}, params: {size: 16}}
  high_maps: {type: map.noise, foreach: z, in: {z: high.values}, params: {size: 16}}
  low_stats: {type: map.stats, foreach: map, in: {map: low_maps.map}}
  high_stats: {type: map.stats, foreach: map, in: {map: high_maps.map}}
  low_each: {type: metrics.gather, in: {frames: low_stats.metrics}, params: {stats: [max], per_frame: true}}
  high_each: {type: metrics.gather, in: {frames: high_stats.metrics}, params: {stats: [max], per_frame: true}}
  auroc: {type: metrics.auroc, in: {negatives: low_stats.metrics, positives: high_stats.metrics}, params: {score: mean, threshold: 0}}
  same: {type: metrics.auroc, in: {negatives: low_stats.metrics, positives: low_stats.metrics}, params: {score: mean}}
  both: {type: metrics.merge, in: {low_: low_each.metrics, high_: high_each.metrics}}
  largest: {type: metrics.largest, in: {metrics: both.metrics}, params: {largest: ["top=low_mean_max,high_mean_max"]}}
outputs:
  auroc: auroc.metrics
  same: {from: same.metrics, metrics_prefix: same_}
  each: both.metrics
  largest: {from: largest.metrics, metrics_prefix: largest_}
)");
  auto r = sh("run g.yaml --out A --cache c", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  std::vector<double> low, high;
  for (int i = 0; i < 6; ++i) low.push_back(m[fmt::format("low_mean_{:03d}", i)].get<double>());
  for (int i = 0; i < 5; ++i) high.push_back(m[fmt::format("high_mean_{:03d}", i)].get<double>());
  double wins = 0;
  for (double p : high)
    for (double q : low) wins += p > q ? 1 : p == q ? 0.5 : 0;
  const double expected = wins / 30;
  EXPECT_GT(expected, 0.0);  // the two sets overlap: neither 0 nor 1 is a given
  EXPECT_LT(expected, 1.0);
  EXPECT_DOUBLE_EQ(m["auroc"].get<double>(), expected) << m;
  auto share_above_zero = [](const std::vector<double>& v) {
    return double(std::count_if(v.begin(), v.end(), [](double x) { return x > 0; })) / double(v.size());
  };
  EXPECT_DOUBLE_EQ(m["negatives_above"].get<double>(), share_above_zero(low));
  EXPECT_DOUBLE_EQ(m["positives_above"].get<double>(), share_above_zero(high));
  EXPECT_EQ(m["negatives"].get<double>(), 6);
  EXPECT_EQ(m["positives"].get<double>(), 5);
  EXPECT_DOUBLE_EQ(m["same_auroc"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m["largest_top"].get<double>(), std::max(m["low_mean_max"].get<double>(), m["high_mean_max"].get<double>()));
  std::string text = furrow::test::read_text(d.path / "g.yaml");
  text.replace(text.find("score: mean, threshold: 0"), 11, "score: maen");
  d.write("bad.yaml", text);
  auto bad = sh("run bad.yaml --out B --cache c", d.path);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("input 'negatives' frame 0 has no metric 'maen'"), std::string::npos) << bad.out;
}

TEST(Cli, SigintStopsThenResumedRunReusesFinishedWork) {
  TempDir d;
  d.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 60}}
  s: {type: test.sleep, foreach: x, in: {x: r.values}, params: {seconds: 0.05}}
  len: {type: seq.length, in: {frames: s.y}}
outputs:
  count: len.count
)");
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(d.path.c_str()) != 0) _exit(99);
    int fd = open("first.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::string plugin = test_plugin();
    execl(FURROW_BIN, FURROW_BIN, "run", "g.yaml", "--cache", "c", "--out", "A", "-j", "1", "--plugin", plugin.c_str(),
          (char*)nullptr);
    _exit(98);
  }
  // Interrupt once some frames are stored (not after a fixed time: start-up
  // of the binary, which loads libtorch, varies with the machine's load).
  auto stored = [&] { return furrow::test::packed_frames(d.path / "c", "s").size(); };
  for (int i = 0; i < 600 && stored() < 12; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  double stop_secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << furrow::test::read_text(d.path / "first.log");
  EXPECT_EQ(WEXITSTATUS(status), 130) << furrow::test::read_text(d.path / "first.log");
  EXPECT_LT(stop_secs, 10.0);
  auto first = read_json(d.path / "A" / "run.json");
  EXPECT_EQ(first["run"]["status"], "interrupted");
  auto r = sh("run g.yaml --cache c --out B -j 1 --plugin " + test_plugin(), d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  auto second = read_json(d.path / "B" / "run.json");
  for (auto& n : second["nodes"]) {
    if (n["id"] == "r") {
      EXPECT_EQ(n["status"], "cached");
    }
    if (n["id"] == "s") {
      EXPECT_EQ(n["status"], "computed");
      EXPECT_GT(n["frames_reused"].get<int>(), 5);
      EXPECT_LT(n["frames_reused"].get<int>(), 60);
    }
  }
  EXPECT_EQ(furrow::test::read_text(d.path / "B" / "count.txt"), "60\n");
}

TEST(Cli, ExplainDotAndCacheCommands) {
  TempDir d;
  d.write("g.yaml", "nodes:\n  n: {type: map.noise, params: {size: 32}}\n  b: {type: map.blur, in: {map: n.map}}\n");
  EXPECT_EQ(sh("run g.yaml --cache c --out A", d.path).code, 0);
  auto ex = sh("explain g.yaml --cache c --set b.sigma=3", d.path);
  EXPECT_EQ(ex.code, 0);
  EXPECT_NE(ex.out.find("param sigma changed: 1 -> 3"), std::string::npos) << ex.out;
  EXPECT_NE(ex.out.find("1 of 2 nodes would compute"), std::string::npos) << ex.out;
  auto dot = sh("dot g.yaml --cache c", d.path);
  EXPECT_NE(dot.out.find("digraph furrow"), std::string::npos);
  EXPECT_NE(dot.out.find("\"n\" -> \"b\""), std::string::npos) << dot.out;
  auto ls = sh("cache ls --cache c", d.path);
  EXPECT_NE(ls.out.find("2 entries"), std::string::npos) << ls.out;
  auto du = sh("cache du --cache c", d.path);
  EXPECT_NE(du.out.find("map.noise"), std::string::npos) << du.out;
  auto gc = sh("cache gc --max-size 0 --cache c", d.path);
  EXPECT_NE(gc.out.find("removed 2"), std::string::npos) << gc.out;
  EXPECT_EQ(sh("cache gc --cache c", d.path).code, 2);
  EXPECT_EQ(sh("cache clear --cache c", d.path).code, 0);
  auto again = sh("explain g.yaml --cache c", d.path);
  EXPECT_NE(again.out.find("never computed"), std::string::npos) << again.out;
}

// The dataset graph, shrunk by vars so it runs in seconds: every required
// metric is written, the renders exist, and a second run is all cached.
TEST(Cli, DatasetGraphWritesItsMetricsAndRerunsCached) {
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
  auto a = sh("run " + graph + " --out A --cache c -j 2" + sets, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  for (const char* k : {"frames_train", "frames_test", "bilinear_rms", "fit_marker_rms", "tensor_roundtrip_rms", "displacement_rms"})
    EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_EQ(m["frames_train"].get<double>() + m["frames_test"].get<double>(), 15.0);  // 1.5 s at 10 fps
  EXPECT_LT(m["tensor_roundtrip_rms"].get<double>(), m["displacement_rms"].get<double>());
  for (const char* f : {"renders_coarse.png", "renders_detailed.png", "renders_displacement.png", "renders_expression_wrinkles.png"})
    EXPECT_TRUE(fs::exists(d.path / "A" / f)) << f;
  auto b = sh("run " + graph + " --out B --cache c -j 2" + sets, d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  {
    // Held: a range-for over a temporary's member would read freed memory.
    const auto record = read_json(d.path / "B" / "run.json");
    for (auto& n : record["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
  }
}

// Whole subjects held out of the learning: the last ones, every frame of
// them and none of the others, the maps paired with them; each frame says
// the age its capture gave its subject (drawn between age_min and age_max).
// A figure's grid (face.grid: every subject × expression × age, zipped),
// wrinkles made per cell at the cell's age, compared with mesh.patterns and
// joined by seq.concat: against themselves the patterns correlate perfectly
// and each is closest to its own truth (each pair apart); results swapped
// within their pairs are each closer to the other's; older cells are deeper.
TEST(Cli, AGridOfSubjectsExpressionsAndAgesGivesEveryCellItsOwnWrinkles) {
  furrow::test::TempDir d;
  d.write("g.yaml", R"(nodes:
  face: {type: face.procedural, params: {rows: 40}}
  people: {type: face.subjects, in: {model: face.model}, params: {count: 2, seed: 5}}
  expressions:
    type: face.expression_set
    in: {model: face.model}
    params: {expressions: [browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R, browDown_L+browDown_R]}
  grid: {type: face.grid, in: {identities: people.identities, expressions: expressions.expressions}, params: {ages: [25, 75]}}
  wrinkles:
    type: face.wrinkles
    foreach: [identity, expression, age]
    in: {model: face.model, identity: grid.identities, expression: grid.expressions, age: grid.ages}
  same: {type: mesh.patterns, in: {results: wrinkles.coarse, truths: wrinkles.coarse}, params: {group_stride: 4}}
  young: {type: seq.slice, in: {frames: wrinkles.coarse}, params: {step: 2}}
  old: {type: seq.slice, in: {frames: wrinkles.coarse}, params: {start: 1, step: 2}}
  ages: {type: mesh.kept_depth, in: {meshes: old.frames, truths: young.frames}}
  both: {type: seq.concat, in: {first: young.frames, second: old.frames}}
  # Each young cell's result is its old cell's truth and the other way round:
  # every result is closer to the other truth of its pair.
  swapped: {type: seq.concat, in: {first: old.frames, second: young.frames}}
  crossed: {type: mesh.patterns, in: {results: swapped.frames, truths: both.frames}, params: {group_stride: 4}}
  count: {type: seq.length, in: {frames: both.frames}}
outputs:
  same: same.metrics
  crossed: {from: crossed.metrics, metrics_prefix: crossed_}
  ages: {from: ages.metrics, metrics_prefix: old_over_young_}
  count: count.count
)");
  auto r = sh("run g.yaml --out O --cache c", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "O" / "metrics.json");
  EXPECT_NEAR(m["pattern_correlation"].get<double>(), 1.0, 1e-9) << m;
  EXPECT_EQ(m["own_truth_closer"].get<double>(), 1.0) << m;
  EXPECT_EQ(m["pairs"].get<double>(), 28.0) << m;  // 8 cells
  EXPECT_EQ(m["pairs_apart"].get<double>(), 1.0) << m;
  EXPECT_EQ(m["group_pairs"].get<double>(), 4.0) << m;  // cells i and i + 4
  EXPECT_EQ(m["crossed_pairs_apart"].get<double>(), 0.0) << m;
  EXPECT_EQ(m["crossed_own_truth_closer"].get<double>(), 0.0) << m;
  EXPECT_EQ(m["crossed_group_pairs"].get<double>(), 4.0) << m;
  // Each cell at 75 against the same cell at 25: deeper, the same lines.
  EXPECT_GT(m["old_over_young_kept"].get<double>(), 1.2) << m;
  EXPECT_EQ(furrow::test::read_text(d.path / "O" / "count.txt"), "8\n");
}

TEST(Cli, DatasetGraphHoldsOutWholeSubjectsWithTheirAges) {
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=3 --set seconds=1 --set model_subjects=5 --set map_size=32 --set held_out_subjects=1"
                           " --set age_min=30 --set age_max=60";
  auto a = sh("run " + graph + " --out A --cache c -j 2" + sets, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  EXPECT_EQ(m["subjects_captured"].get<double>(), 2) << m;
  EXPECT_EQ(m["subjects_held_out"].get<double>(), 1) << m;
  EXPECT_EQ(m["frames_held_out"].get<double>(), 10) << m;  // 1 s at 10 fps
  EXPECT_EQ(m["frames_captured"].get<double>(), 20) << m;
  EXPECT_EQ(m["frames_train"].get<double>() + m["frames_test"].get<double>(), 20.0) << m;
  // The captures say their subjects' ages, in the range asked for.
  std::set<double> ages;
  for (const auto& e : fs::recursive_directory_iterator(d.path / "c")) {
    if (e.path().filename() != "capture.yaml") continue;
    const std::string text = furrow::test::read_text(e.path());
    const size_t at = text.find("\nage: ");
    ASSERT_NE(at, std::string::npos) << e.path() << ":\n" << text;
    const double age = std::stod(text.substr(at + 6));
    EXPECT_GE(age, 30) << e.path();
    EXPECT_LE(age, 60) << e.path();
    ages.insert(age);
  }
  EXPECT_EQ(ages.size(), 3u) << "each subject has an age of its own";
  // Holding out every subject leaves nothing to learn from: an error naming the param.
  auto all = sh("run " + graph + " --out B --cache c -j 2" + sets + " --set held_out_subjects=3", d.path);
  EXPECT_EQ(all.code, 1) << all.out;
  EXPECT_NE(all.out.find("held_out"), std::string::npos) << all.out;
}

// Four `furrow run`s of the (shrunk) dataset graph at once on one cold
// cache, five times: every run exits 0 with the same outputs, and the cache
// stays usable (a later run is all cached). Before the per-key lock
// (graph/store/key_lock.h) 18 of 24 such runs failed: they wrote the same
// capture.synthesize work folder at once, and a half-renamed folder broke
// every later run on that cache.
TEST(Cli, ConcurrentColdRunsOnOneCacheAgree) {
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
  for (int round = 0; round < 5; ++round) {
    const std::string cache = "c" + std::to_string(round);
    std::string cmd = "cd '" + d.path.string() + "' && (";
    for (int k = 0; k < 4; ++k) {
      const std::string tag = std::to_string(round) + "_" + std::to_string(k);
      cmd += "(" + std::string(FURROW_BIN) + " run " + graph + " --out O" + tag + " --cache " + cache + " -j 1" + sets + " > log" + tag +
             " 2>&1; echo $? > rc" + tag + ") & ";
    }
    cmd += "wait)";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string first = std::to_string(round) + "_0";
    for (int k = 0; k < 4; ++k) {
      const std::string tag = std::to_string(round) + "_" + std::to_string(k);
      EXPECT_EQ(furrow::test::read_text(d.path / ("rc" + tag)), "0\n") << "round " << round << " run " << k << ":\n"
                                                                      << furrow::test::read_text(d.path / ("log" + tag));
      for (const char* f : {"metrics.json", "renders_coarse.png", "renders_displacement.png"})
        EXPECT_EQ(furrow::test::read_text(d.path / ("O" + tag) / f), furrow::test::read_text(d.path / ("O" + first) / f))
            << "round " << round << " run " << k << ": " << f;
    }
    auto again = sh("run " + graph + " --out A" + std::to_string(round) + " --cache " + cache + " -j 1" + sets, d.path);
    ASSERT_EQ(again.code, 0) << again.out;
    {
      // Held: a range-for over a temporary's member would read freed memory.
      const auto record = read_json(d.path / ("A" + std::to_string(round)) / "run.json");
      for (auto& n : record["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
    }
  }
}

// `furrow cache gc --max-size 0` and `cache clear`, one after the other in
// a loop, while a run of the (shrunk) dataset graph computes on that cache:
// the run exits 0 with a run alone's outputs, the sweeps say what they kept
// for it, and once it has ended a gc takes everything, lock files too.
// Six times, as the six tries that all failed before run leases
// (graph/store/run_lease.h).
TEST(Cli, GcAndClearDuringARunTakeNothingItUses) {
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
  auto alone = sh("run " + graph + " --out alone --cache solo -j 1 -q" + sets, d.path);
  ASSERT_EQ(alone.code, 0) << alone.out;
  const std::string bin = FURROW_BIN;
  for (int round = 0; round < 6; ++round) {
    const std::string r = std::to_string(round), cache = "c" + r;
    const std::string cmd = "cd '" + d.path.string() + "' || exit 1; (" + bin + " run " + graph + " --out O" + r + " --cache " + cache +
                            " -j 1 -q" + sets + " > log" + r + " 2>&1; echo $? > rc" + r +
                            ") & p=$!; n=0; while kill -0 $p 2>/dev/null; do " + "if [ $((n % 2)) = 0 ]; then " + bin +
                            " cache gc --max-size 0 --cache " + cache + "; else " + bin + " cache clear --cache " + cache +
                            "; fi >> sweeps" + r + " 2>&1; n=$((n+1)); sleep 0.2; done; wait $p";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(furrow::test::read_text(d.path / ("rc" + r)), "0\n") << furrow::test::read_text(d.path / ("log" + r));
    for (const char* f : {"metrics.json", "renders_coarse.png", "renders_displacement.png", "renders_expression_wrinkles.png"})
      EXPECT_EQ(furrow::test::read_text(d.path / ("O" + r) / f), furrow::test::read_text(d.path / "alone" / f))
          << "round " << r << ": " << f;
    const std::string sweeps = furrow::test::read_text(d.path / ("sweeps" + r));
    EXPECT_NE(sweeps.find("that 1 live run(s) use"), std::string::npos) << sweeps;
    auto after = sh("cache gc --max-size 0 --cache " + cache, d.path);
    ASSERT_EQ(after.code, 0) << after.out;
    EXPECT_EQ(after.out.find("kept"), std::string::npos) << after.out;
    EXPECT_TRUE(fs::is_empty(d.path / cache / "locks")) << "every lock file goes once no run holds it";
  }
}

// A cache on a filesystem that fills up during a run (a 200 MiB tmpfs, 150
// MiB of it taken by a file): the run fails naming the cache and what to do,
// leaves no half-written file, and once the space is free again the same
// command finishes with a run alone's outputs, reusing what had finished.
// Mounting needs root: the test skips, saying so, without it.
TEST(Cli, AFullCacheDiskFailsNamingTheCacheAndTheRerunAfterFreeingItIsIdentical) {
  furrow::test::TempDir d;
  const fs::path mnt = d.path / "small";
  fs::create_directories(mnt);
  if (::geteuid() != 0 || std::system(("mount -t tmpfs -o size=200m tmpfs '" + mnt.string() + "' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "mounting a small tmpfs needs root (and a kernel that allows it): the full-disk case is not tried here";
  struct Unmount {
    fs::path at;
    ~Unmount() { (void)std::system(("umount '" + at.string() + "'").c_str()); }
  } unmount{mnt};
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
  auto alone = sh("run " + graph + " --out alone --cache solo -j 1 -q" + sets, d.path);
  ASSERT_EQ(alone.code, 0) << alone.out;
  ASSERT_EQ(std::system(("head -c 150M /dev/zero > '" + (mnt / "filler").string() + "'").c_str()), 0);
  const std::string cache = (mnt / "c").string();
  auto full = sh("run " + graph + " --out O --cache " + cache + " -j 1 -q" + sets, d.path);
  EXPECT_EQ(full.code, 1) << full.out;
  EXPECT_NE(full.out.find("the cache " + cache + " is full"), std::string::npos) << full.out;
  EXPECT_NE(full.out.find("furrow cache gc --max-size SIZE --cache " + cache), std::string::npos) << full.out;
  for (auto& e : fs::recursive_directory_iterator(mnt / "c"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "a half-written file left: " << e.path();
  fs::remove(mnt / "filler");
  auto again = sh("run " + graph + " --out O --cache " + cache + " -j 1" + sets, d.path);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find(" cached "), std::string::npos) << "what finished before the disk filled is reused:\n" << again.out;
  for (const char* f : {"metrics.json", "renders_coarse.png", "renders_displacement.png", "renders_expression_wrinkles.png"})
    EXPECT_EQ(furrow::test::read_text(d.path / "O" / f), furrow::test::read_text(d.path / "alone" / f)) << f;
}

// Two Unix users of one group on a cache `furrow cache init --group` made:
// the second runs what the first computed from the cache, both compute a
// cold variant at once with the same outputs, entries closed to the second
// are recomputed with a warning that says so, and the second's gc takes
// the first's entries and lock files. Without the init the second user's run
// failed at once (the first's folders were not group-writable). Making
// users needs root: the test skips, saying so, without it.
TEST(Cli, TwoUsersOfOneGroupShareACache) {
  furrow::test::TempDir d;
  const std::string tag = std::to_string(::getpid()), group = "furrowt" + tag, u1 = "furrowa" + tag, u2 = "furrowb" + tag;
  if (::geteuid() != 0 || std::system(("groupadd " + group + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "making a Unix group and two users needs root: the group cache is not tried here";
  struct Remove {
    std::string group, u1, u2;
    ~Remove() { (void)std::system(("userdel " + u1 + " 2>/dev/null; userdel " + u2 + " 2>/dev/null; groupdel " + group).c_str()); }
  } remove{group, u1, u2};
  for (const std::string& u : {u1, u2}) ASSERT_EQ(std::system(("useradd -M -N -g " + group + " -s /bin/sh " + u).c_str()), 0);
  fs::permissions(d.path, fs::perms::all);
  const std::string graph_file = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  if (std::system(
          ("runuser -u " + u1 + " -- sh -c \"" + FURROW_BIN + " --version && test -r '" + graph_file + "'\" > /dev/null 2>&1").c_str()) !=
      0)
    GTEST_SKIP() << "another user cannot run " << FURROW_BIN << " or read " << graph_file
                 << " here (a folder above them closed to others, or no runuser): the group cache is not tried";
  const std::string cache = (d.path / "shared").string();
  auto init = sh("cache init --group " + group + " --cache " + cache, d.path);
  ASSERT_EQ(init.code, 0) << init.out;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5";
  auto as = [&](const std::string& user, const std::string& args, const std::string& log) {
    return "runuser -u " + user + " -- sh -c \"cd '" + d.path.string() + "' && " + FURROW_BIN + " " + args + "\" > '" +
           (d.path / log).string() + "' 2>&1";
  };
  ASSERT_EQ(std::system(as(u1, "run " + graph + " --out A --cache " + cache + " -j 1 -q" + sets, "a.log").c_str()), 0)
      << furrow::test::read_text(d.path / "a.log");
  ASSERT_EQ(std::system(as(u2, "run " + graph + " --out B --cache " + cache + " -j 1" + sets, "b.log").c_str()), 0)
      << furrow::test::read_text(d.path / "b.log");
  EXPECT_NE(furrow::test::read_text(d.path / "b.log").find("28 nodes: 28 cached"), std::string::npos)
      << furrow::test::read_text(d.path / "b.log");
  const std::string variant = " --set map_size=32";
  const std::string both =
      "(" + as(u1, "run " + graph + " --out C --cache " + cache + " -j 1 -q" + sets + variant, "c.log") + "; echo $? > c.rc) & (" +
      as(u2, "run " + graph + " --out D --cache " + cache + " -j 1 -q" + sets + variant, "d.log") + "; echo $? > d.rc); wait";
  ASSERT_EQ(std::system(("cd '" + d.path.string() + "' || exit 1; " + both).c_str()), 0);
  EXPECT_EQ(furrow::test::read_text(d.path / "c.rc"), "0\n") << furrow::test::read_text(d.path / "c.log");
  EXPECT_EQ(furrow::test::read_text(d.path / "d.rc"), "0\n") << furrow::test::read_text(d.path / "d.log");
  for (const char* f : {"metrics.json", "renders_coarse.png", "renders_displacement.png"})
    EXPECT_EQ(furrow::test::read_text(d.path / "C" / f), furrow::test::read_text(d.path / "D" / f)) << f;
  // Entries the other user may not read (mode 000): said so, with what to
  // do, and recomputed, not called corrupt.
  std::vector<fs::path> closed;
  for (auto& e : fs::recursive_directory_iterator(fs::path(cache) / "objects"))
    if (e.path().extension() == ".frc") closed.push_back(e.path());
  ASSERT_FALSE(closed.empty());
  for (const fs::path& p : closed) fs::permissions(p, fs::perms::none);
  ASSERT_EQ(std::system(as(u2, "run " + graph + " --out E --cache " + cache + " -j 1" + sets + variant, "e.log").c_str()), 0)
      << furrow::test::read_text(d.path / "e.log");
  const std::string e_log = furrow::test::read_text(d.path / "e.log");
  EXPECT_NE(e_log.find(".frc: Permission denied); it will be recomputed"), std::string::npos) << e_log;
  EXPECT_NE(e_log.find("furrow cache init --group G --cache " + cache), std::string::npos) << e_log;
  EXPECT_EQ(e_log.find("corrupt"), std::string::npos) << e_log;
  for (const char* f : {"metrics.json", "renders_coarse.png", "renders_displacement.png"})
    EXPECT_EQ(furrow::test::read_text(d.path / "E" / f), furrow::test::read_text(d.path / "C" / f)) << f;
  // A cache in a folder the user may not write: the run says so, naming it.
  fs::create_directories(d.path / "closed");
  fs::permissions(d.path / "closed",
                  fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  EXPECT_NE(std::system(as(u2, "run " + graph + " --out F --cache closed/c -j 1 -q" + sets, "f.log").c_str()), 0);
  EXPECT_NE(furrow::test::read_text(d.path / "f.log").find("the cache " + (d.path / "closed" / "c").string() + " is not writable here"),
            std::string::npos)
      << furrow::test::read_text(d.path / "f.log");
  ASSERT_EQ(std::system(as(u2, "cache gc --max-size 0 --cache " + cache, "gc.log").c_str()), 0)
      << furrow::test::read_text(d.path / "gc.log");
  EXPECT_TRUE(fs::is_empty(fs::path(cache) / "locks")) << furrow::test::read_text(d.path / "gc.log");
  size_t files = 0;
  for (auto& e : fs::recursive_directory_iterator(fs::path(cache) / "objects")) files += e.is_regular_file();
  EXPECT_EQ(files, 0u) << "the other user's entries went too: " << furrow::test::read_text(d.path / "gc.log");
}

// A swept value that reads as a path ("../../../escape", which used to
// write into the folder above the run folder) names its variant's
// folder inside the run folder, never outside it: the folder name keeps the
// label with the path characters replaced.
namespace {
// The cache entries (objects/*/*.frc) whose header names node `node_id`,
// frame lists ("furrow.frames") left out or only those.
std::vector<fs::path> entries_of(const fs::path& cache, const std::string& node_id, bool frame_lists) {
  std::vector<fs::path> out;
  for (auto& e : fs::recursive_directory_iterator(cache / "objects")) {
    if (e.path().extension() != ".frc") continue;
    const std::string bytes = furrow::test::read_text(e.path()).substr(0, 400);
    // The header's node id (u64 length, then the text): `node_id`, or
    // `node_id@variant` where sweep variants compute it apart.
    bool named = false;
    for (size_t at = bytes.find(node_id); at != std::string::npos && at >= 8; at = bytes.find(node_id, at + 1)) {
      uint64_t n = 0;
      std::memcpy(&n, bytes.data() + at - 8, 8);
      const std::string id = bytes.substr(at, n);
      named = named || id == node_id || id.rfind(node_id + "@", 0) == 0;
    }
    const bool list = bytes.find("furrow.frames") != std::string::npos;
    if (named && list == frame_lists) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void flip_middle_byte(const fs::path& f) {
  std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
  const auto at = std::streamoff(fs::file_size(f) / 2);
  io.seekg(at);
  const char c = char(io.get());
  io.seekp(at);
  io.put(char(c ^ 0x5a));
}
}  // namespace

// Every frame of a foreach output damaged, a payload byte flipped in each
// record of its packs (headers and lengths still read right), and one of its
// frame lists holding the other's entry under its name. One rerun
// recomputes them all, exits 0, gives the same outputs and lists the repairs.
TEST(Cli, EveryCorruptFrameOfAForeachIsRepairedInOneRerun) {
  TempDir d;
  copy_tour(d.path);
  const std::string small = " --set frames=12 --set size=48 -j 2";
  auto a = sh("run tour.yaml --out A --cache c" + small, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  // detail's frames feed the exported first four (seq.slice refers to them).
  const auto detail = furrow::test::packed_frames(d.path / "c", "detail");
  ASSERT_EQ(detail.size(), 24u);  // 12 frames, two blur widths, in their packs
  for (const auto& frame : detail) furrow::test::damage_packed(frame.at);
  // And the frame lists: one holds the other's entry under its name.
  const auto lists = entries_of(d.path / "c", "detail", true);
  ASSERT_EQ(lists.size(), 2u);
  fs::copy_file(lists[1], lists[0], fs::copy_options::overwrite_existing);

  auto b = sh("run tour.yaml --out B --cache c" + small, d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("is corrupt (checksum mismatch in "), std::string::npos) << b.out;  // names the pack
  EXPECT_NE(b.out.find("stored under another key"), std::string::npos) << b.out;
  const auto run = read_json(d.path / "B" / "run.json");
  EXPECT_EQ(run["run"]["status"], "ok");
  EXPECT_EQ(run["cache_repairs"].size(), 25u) << run["cache_repairs"];  // 24 frames and a list
  for (auto& n : run["nodes"])
    if (n["id"].get<std::string>().rfind("detail@", 0) == 0) EXPECT_EQ(n["status"], "computed") << n;
  EXPECT_EQ(read_json(d.path / "A" / "metrics.json"), read_json(d.path / "B" / "metrics.json"));
  for (const char* png : {"smooth.sigma=1.0/detail/000000.png", "smooth.sigma=4.0/detail/000003.png"})
    EXPECT_EQ(furrow::test::read_text(d.path / "A" / png), furrow::test::read_text(d.path / "B" / png)) << png;
  auto c = sh("run tour.yaml --out C --cache c" + small, d.path);
  ASSERT_EQ(c.code, 0) << c.out;
  const auto again = read_json(d.path / "C" / "run.json");
  EXPECT_TRUE(again["cache_repairs"].empty());
  for (auto& n : again["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
}

// A file a node wrote in its work folder (capture.synthesize's captures) is
// verified like a cache entry: one byte changed, the next run that needs it
// recomputes the node (which rewrites the file as it was) instead of
// reading the damaged one, and says so.
TEST(Cli, ADamagedFileInAWorkFolderIsRecomputedNotHandedOn) {
  TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  const std::string sets = " --cache c -j 2 --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
  auto a = sh("run " + graph + " --out A" + sets, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  std::vector<fs::path> npys;
  for (auto& e : fs::recursive_directory_iterator(d.path / "c" / "work"))
    if (e.path().extension() == ".npy" && e.path().string().find("/captures/") != std::string::npos) npys.push_back(e.path());
  ASSERT_FALSE(npys.empty());
  std::sort(npys.begin(), npys.end());
  const fs::path victim = npys[npys.size() / 2];
  const std::string original = furrow::test::read_text(victim);
  flip_middle_byte(victim);
  auto b = sh("run " + graph + " --out B --set ingest.fps=5" + sets, d.path);  // ingest reads the captures again
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find(victim.string() + " changed since it was written"), std::string::npos) << b.out;
  const auto run = read_json(d.path / "B" / "run.json");
  ASSERT_EQ(run["cache_repairs"].size(), 1u) << run["cache_repairs"];
  EXPECT_EQ(run["cache_repairs"][0]["node"], "capture");
  for (auto& n : run["nodes"])
    if (n["id"] == "capture") EXPECT_EQ(n["status"], "computed");
  EXPECT_EQ(furrow::test::read_text(victim), original) << "the recomputed capture is the one first written";
}

// Paths that are not data: a FIFO (reading it would block for ever) as an
// input file param and as an include, and a kernel file. Each is an error at
// its file:line before anything runs; before, a path param under /proc threw
// past validate (exit 134).
TEST(Cli, PathsThatAreNotDataAreErrorsAtTheirLine) {
  TempDir d;
  ASSERT_EQ(::mkfifo((d.path / "pipe").c_str(), 0600), 0);
  d.write("param.yaml", "nodes:\n  m: {type: mesh.load, params: {file: pipe}}\n");
  auto p = sh("validate param.yaml", d.path);
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.out.find("param.yaml:2:"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("is neither a file nor a folder"), std::string::npos) << p.out;
  d.write("inc.yaml", "include:\n  g: pipe\nnodes:\n  n: {type: map.noise, params: {size: 8}}\n");
  auto i = sh("run inc.yaml --cache c --out o", d.path);
  EXPECT_EQ(i.code, 2);
  EXPECT_NE(i.out.find("inc.yaml:2:"), std::string::npos) << i.out;
  EXPECT_NE(i.out.find("is not a regular file"), std::string::npos) << i.out;
  d.write("proc.yaml", "nodes:\n  m: {type: mesh.load, params: {file: /proc/self/status}}\n");
  auto k = sh("explain proc.yaml --cache c", d.path);
  EXPECT_EQ(k.code, 2);
  EXPECT_NE(k.out.find("proc.yaml:2:"), std::string::npos) << k.out;
  EXPECT_NE(k.out.find("is a system file, not data"), std::string::npos) << k.out;
}

TEST(Cli, SweptValuesNeverWriteOutsideTheRunFolder) {
  TempDir d;
  fs::create_directories(d.path / "w");
  d.write("w/g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 2}}
  sq: {type: test.square, foreach: x, in: {x: r.values}}
outputs:
  y: sq.y
sweep:
  grid: {sq.log: ["", "../../../escape"]}
)");
  auto r = sh("run g.yaml --out O --cache c --plugin " + test_plugin(), d.path / "w");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(d.path / "escape"));
  EXPECT_FALSE(fs::exists(d.path / "w" / "escape"));
  EXPECT_TRUE(fs::exists(d.path / "w" / "O" / "sq.log=.._.._.._escape" / "y")) << r.out;
}

// A --cache that cannot be made (a regular file in the way) is a usage
// error naming the path, in every command that opens the cache; it used to
// end in std::terminate (exit 134).
TEST(Cli, ACacheThatCannotBeMadeIsAUsageErrorNamingIt) {
  TempDir d;
  copy_tour(d.path);
  d.write("afile", "not a folder");
  for (const std::string cmd : {"run tour.yaml --out O --cache afile", "explain tour.yaml --cache afile/x", "dot tour.yaml --cache afile"}) {
    auto r = sh(cmd, d.path);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("afile"), std::string::npos) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("give --cache a folder"), std::string::npos) << "what to do: " << cmd << "\n" << r.out;
    EXPECT_EQ(r.out.find("terminate called"), std::string::npos) << cmd << "\n" << r.out;
  }
}

TEST(Cli, LearningGraphsValidate) {
  FURROW_SKIP_WITHOUT_LEARNING();
  furrow::test::TempDir d;
  for (const char* g : {"train.yaml", "ablation-loss.yaml", "paper.yaml", "transfer.yaml", "animate.yaml", "demo.yaml",
                        "identities.yaml", "outliers.yaml", "realism.yaml", "dataset.yaml", "paper/fig17.yaml", "paper/fig05.yaml", "paper/fig09.yaml", "paper/sec6.yaml", "paper/table1.yaml",
                        "paper/fig10.yaml", "paper/fig13.yaml", "paper/fig14.yaml"}) {
    auto r = sh("validate " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / g).string(), d.path);
    EXPECT_EQ(r.code, 0) << g << "\n" << r.out;
    EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
  }
}

// The paper's limitation 3 on a tiny budget: a WEN trained on single
// expressions only (no gestures, no opening) given the full brow raise,
// which once kept 0.00 of its depth silently, now warns naming the
// expression (the face fitted on its own, on the whole face); a training
// frame, its expression fitted again for its subject's identity as the
// learning fitted it, does not; strict makes the warning an error naming
// the node and the frame.
TEST(Cli, AnExpressionNeverCapturedWarnsAndStrictStops) {
  FURROW_SKIP_WITHOUT_LEARNING();
  furrow::test::TempDir d;
  const std::string learn = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "learn.yaml").string();
  d.write("g.yaml",
          "vars:\n  subjects: 4\n  held_out_subjects: 1\n  seconds: 1.5\n  model_subjects: 5\n  map_size: 32\n"
          "  vae_epochs: 2\n  wen_epochs: 2\n  gestures: []\n  opening: []\n  strict: false\n"
          "include:\n  learn: {file: " +
              learn + "}\n" + R"(nodes:
  raise: {type: face.expression_set, in: {model: learn.model}, params: {expressions: [browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]}}
  raise_face: {type: face.instance, foreach: expression, in: {model: learn.model, expression: raise.expressions}}
  raise_frame: {type: capture.frame_from_mesh, foreach: mesh, in: {mesh: raise_face.mesh}}
  trained: {type: seq.slice, in: {frames: learn.split.train}, params: {stop: 1}}
  trained_fitted: {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: trained.frames}}
  raise_fitted: {type: bilinear.fit, foreach: frame, in: {bilinear: learn.bilinear, frame: raise_frame.frame}, params: {identity: frame, markers: dense}}
  fitted: {type: seq.concat, in: {first: trained_fitted.frame, second: raise_fitted.frame}}
  maps: {type: wen.predict, foreach: frame, in: {vae: learn.vae.model, wen: learn.wen.model, frame: fitted.frames}, params: {strict: "${strict}"}}
  scores: {type: metrics.gather, in: {frames: maps.novelty}, params: {stats: [max], per_frame: true}}
outputs:
  scores: scores.metrics
)");
  auto r = sh("run g.yaml --out O --cache c -j 2", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = read_json(d.path / "O" / "metrics.json");
  EXPECT_LT(m["novelty_expression_000"].get<double>(), 1.0) << m;  // a training frame's own expression
  EXPECT_GT(m["novelty_expression_001"].get<double>(), 1.0) << m;  // the full raise, never captured
  EXPECT_EQ(m["novelty_unusual_001"].get<double>(), 1.0) << m;
  EXPECT_NE(r.out.find("maps: frame 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("outside what the WEN was trained on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the expression ("), std::string::npos) << r.out;
  auto strict = sh("run g.yaml --out S --cache c -j 2 --set strict=true", d.path);
  EXPECT_NE(strict.code, 0) << strict.out;
  EXPECT_NE(strict.out.find("node 'maps'"), std::string::npos) << strict.out;
  EXPECT_NE(strict.out.find("frame 1"), std::string::npos) << strict.out;
}

TEST(Cli, LossAblationWritesTable1MetricsAndTheSweepTable) {
  FURROW_SKIP_WITHOUT_LEARNING();
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "ablation-loss.yaml").string();
  const std::string sets = " --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32 --set held_out_subjects=1"
                           " --set vae_epochs=2 --set wen_epochs=2";
  auto a = sh("run " + graph + " --out T --cache c -j 2" + sets, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "T" / "metrics.json");
  for (const char* model : {"vae", "wen"})
    for (const char* loss : {"edge", "l1"})
      for (const char* stat : {"mean", "sd", "median"}) {
        const std::string k = std::string(model) + "_" + loss + "_" + stat;
        ASSERT_TRUE(m.contains(k)) << k;
        EXPECT_GT(m[k].get<double>(), 0) << k;
      }
  const std::string csv = furrow::test::read_text(d.path / "T" / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;  // header + one row per loss
  EXPECT_NE(csv.find("vae.mean"), std::string::npos) << csv;
  EXPECT_NE(csv.find("loss=l1,l1"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(d.path / "T" / "sweep.md"));
  EXPECT_TRUE(fs::exists(d.path / "T" / "loss=edge" / "table1.md"));
  // The dataset ran once for both variants.
  const auto run = read_json(d.path / "T" / "run.json");
  size_t captures = 0;
  for (auto& n : run["nodes"]) captures += n["type"] == "capture.synthesize";
  EXPECT_EQ(captures, 1u);
}

// The geometry nodes through the engine: registration of one procedural face
// onto another of other resolution and identity, adaptive subdivision of a
// wrinkled face; a rerun is cached; a marker out of range fails naming it.
TEST(Cli, GeometryNodesRegisterAndSubdivide) {
  TempDir d;
  d.write("geo.yaml", R"(
nodes:
  ref: {type: face.procedural, params: {rows: 40}}
  tgt: {type: face.procedural, params: {rows: 70}}
  ref_n: {type: face.instance, in: {model: ref.model}}
  tgt_n:
    type: face.instance
    in: {model: tgt.model}
    params: {identity: [0.8, -0.5, 0.3, 0.6]}
  reg:
    type: mesh.register
    in: {source: ref_n.mesh, target: tgt_n.mesh, source_model: ref.model, target_model: tgt.model}
  wr:
    type: face.wrinkles
    in: {model: ref.model}
    params: {expressions: [browInnerUp_L=1, browInnerUp_R=1]}
  sub:
    type: mesh.subdivide
    in: {mesh: wr.coarse}
    params: {epsilon: 0.01, levels: 2, rule: all}
  ref_true:
    type: face.instance
    in: {model: ref.model}
    params: {expressions: [jawOpen=0.5, browInnerUp_L=1, browInnerUp_R=1]}
  tgt_e:
    type: face.instance
    in: {model: tgt.model}
    params: {identity: [0.8, -0.5, 0.3, 0.6], expressions: [jawOpen=0.5, browInnerUp_L=1, browInnerUp_R=1]}
  dt:
    type: transfer.expression
    in: {reference: ref_n.mesh, target_neutral: tgt_n.mesh, target_expression: tgt_e.mesh,
         reference_model: ref.model, target_model: tgt.model, truth: ref_true.mesh}
  dt_shared:
    type: transfer.expression
    in: {reference: ref_n.mesh, target_neutral: tgt_n.mesh, target_expression: tgt_e.mesh,
         reference_model: ref.model, target_model: tgt.model, truth: ref_true.mesh, registered_neutral: reg.registered}
outputs:
  transfer: {from: dt.metrics, metrics_prefix: dt_}
  transfer_shared: {from: dt_shared.metrics, metrics_prefix: shared_}
  registration: {from: reg.metrics}
  subdivision: {from: sub.metrics}
  registered: reg.registered
  subdivided: sub.mesh
)");
  auto a = sh("run geo.yaml --out A --cache c", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  EXPECT_LT(m["registration_marker_rms"].get<double>(), 0.1) << m;  // cm; measured 0.056 (landmarks are nearest grid vertices)
  // Over all vertices (measured 0.039; the 1.8% past the target's border float, up to 0.38 cm).
  EXPECT_LT(m["registration_surface_rms"].get<double>(), 0.06) << m;
  EXPECT_LT(m["registration_accepted_rms"].get<double>(), 0.02) << m;
  EXPECT_LT(m["registration_rejected_fraction"].get<double>(), 0.05) << m;
  EXPECT_GT(m["subdivided_faces"].get<double>(), m["input_faces"].get<double>()) << m;
  EXPECT_TRUE(fs::exists(d.path / "A" / "subdivided.obj"));
  EXPECT_LT(m["dt_dt_expression_relative"].get<double>(), 0.2) << m;  // the reference took on the target's expression
  // Given the same registration from mesh.register, the same result.
  EXPECT_NEAR(m["shared_dt_expression_relative"].get<double>(), m["dt_dt_expression_relative"].get<double>(), 1e-9) << m;
  auto b = sh("run geo.yaml --out B --cache c", d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  {
    // Held: a range-for over a temporary's member would read freed memory.
    const auto record = read_json(d.path / "B" / "run.json");
    for (auto& n : record["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
  }
  auto bad = sh("run geo.yaml --out C --cache c --set nothing=1", d.path);  // unknown var: a usage error, exit 2
  EXPECT_EQ(bad.code, 2) << bad.out;
  d.write("bad.yaml", R"(
nodes:
  ref: {type: face.procedural, params: {rows: 40}}
  ref_n: {type: face.instance, in: {model: ref.model}}
  reg:
    type: mesh.register
    in: {source: ref_n.mesh, target: ref_n.mesh}
    params: {source_markers: [0, 1, 2, 99999], target_markers: [0, 1, 2, 3]}
outputs:
  m: {from: reg.metrics}
)");
  auto c = sh("run bad.yaml --out D --cache c", d.path);
  EXPECT_EQ(c.code, 1) << c.out;
  EXPECT_NE(c.out.find("reg"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("99999"), std::string::npos) << c.out;
}

// transfer.wrinkles on a short sequence: the reference's ground-truth
// wrinkles onto another identity and resolution; Eq. 15 (lambda 0.2) gives
// less frame-to-frame change than Eq. 14 (lambda 0) on the same frames.
TEST(Cli, WrinkleTransferNodeRunsEq14AndEq15) {
  TempDir d;
  fs::copy_file(fs::path(FURROW_SOURCE_DIR) / "tests" / "data" / "wrinkle_transfer.yaml", d.path / "wt.yaml");
  auto a = sh("run wt.yaml --out A --cache c --set lambda=0", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  auto b = sh("run wt.yaml --out B --cache c --set lambda=0.2", d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  const auto ma = read_json(d.path / "A" / "metrics.json"), mb = read_json(d.path / "B" / "metrics.json");
  EXPECT_EQ(ma["frames"].get<double>(), 4);
  EXPECT_LT(ma["registration_accepted_rms"].get<double>(), 0.02) << ma;
  EXPECT_LT(ma["registration_rejected_fraction"].get<double>(), 0.1) << ma;
  EXPECT_GT(ma["temporal_jitter"].get<double>(), 0) << ma;
  EXPECT_LT(mb["temporal_jitter"].get<double>(), ma["temporal_jitter"].get<double>()) << ma << mb;
  EXPECT_TRUE(fs::exists(d.path / "B" / "wrinkled" / "000003.obj"));
}

// Subdivision decided by a first transfer's wrinkles (the union over the
// frames) refines the target neutral and every frame alike, and the second
// transfer runs on the refined target, its markers still the landmarks.
TEST(Cli, TransferDecidesTheSubdivisionOfTargetAndFrames) {
  TempDir d;
  for (const char* f : {"wrinkle_transfer.yaml", "subdivided_transfer.yaml"})
    fs::copy_file(fs::path(FURROW_SOURCE_DIR) / "tests" / "data" / f, d.path / f);
  auto a = sh("run subdivided_transfer.yaml --out A --cache c", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  const double in = m["input_faces"].get<double>(), out = m["subdivided_faces"].get<double>();
  EXPECT_GT(m["flagged_faces"].get<double>(), 0) << m;
  // Not the whole face: the forehead's furrows, which since the irregular
  // generator (issue 31) break up and wobble over the forehead's whole width
  // and, 6.5 mm apart, alias on the 60-row reference, flag faces over most
  // of this 24-row target, red-green closure adding their neighbours
  // (measured 438 of 464 refined; 317 with the straight 8 mm lines before).
  EXPECT_LT(m["refined_faces"].get<double>(), 0.95 * in) << m;
  EXPECT_GT(out, in) << m;
  // The 24-row target's landmarks are its nearest grid vertices: measured 0.18 cm.
  EXPECT_LT(m["fine_registration_marker_rms"].get<double>(), 0.25) << m;
  EXPECT_LT(m["fine_registration_accepted_rms"].get<double>(), 0.02) << m;
  EXPECT_LT(m["fine_registration_rejected_fraction"].get<double>(), 0.1) << m;
  // Fig. 7: the coarse target keeps a tenth of the wrinkles' depth, the
  // subdivided one most of it (measured 0.11 -> 0.60, error 3.9e-3 -> 1.6e-3 cm).
  EXPECT_LT(m["coarse_wrinkle_kept"].get<double>(), 0.3) << m;
  EXPECT_GT(m["fine_wrinkle_kept"].get<double>(), m["coarse_wrinkle_kept"].get<double>() + 0.3) << m;
  EXPECT_LT(m["fine_wrinkle_rms"].get<double>(), 0.6 * m["coarse_wrinkle_rms"].get<double>()) << m;
  // Every frame has the refined topology.
  const auto first = furrow::test::read_text(d.path / "A" / "fine_frames" / "000000.obj");
  const auto last = furrow::test::read_text(d.path / "A" / "fine_frames" / "000003.obj");
  auto count_lines = [](const std::string& obj, const std::string& tag) {
    size_t n = 0;
    for (size_t p = 0; (p = obj.find("\n" + tag + " ", p)) != std::string::npos; ++p) ++n;
    return n;
  };
  EXPECT_EQ(double(count_lines(first, "f")), out);
  EXPECT_EQ(count_lines(first, "f"), count_lines(last, "f"));
  EXPECT_EQ(count_lines(first, "v"), count_lines(last, "v"));
  // A decision mesh of another topology is an error naming the input.
  d.write("bad.yaml", R"(
include:
  base: {file: wrinkle_transfer.yaml}
nodes:
  sub:
    type: mesh.subdivide
    in: {mesh: base.tgt_n.mesh, decide_by: base.ref_wr.coarse}
    params: {property: displacement, epsilon: 0.01, rule: all, levels: 1}
outputs:
  m: {from: sub.metrics}
)");
  auto b = sh("run bad.yaml --out B --cache c", d.path);
  EXPECT_EQ(b.code, 1) << b.out;
  EXPECT_NE(b.out.find("deciding mesh 0 has another topology"), std::string::npos) << b.out;
}

// graphs/demo.yaml end to end on a tiny budget: the metrics the README
// promises, the renders, the video and the meshes; a rerun is all cached.
TEST(Cli, DemoGraphWritesItsMetricsPicturesAndVideoAndRerunsCached) {
  FURROW_SKIP_WITHOUT_LEARNING();
  furrow::test::TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "demo.yaml").string();
  const std::string sets = " --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32 --set held_out_subjects=1"
                           " --set vae_epochs=2 --set wen_epochs=2 --set target_rows=30"
                           " --set animation_transition=1 --set animation_hold=1";
  auto a = sh("run " + graph + " --out O --cache c -j 2" + sets, d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "O" / "metrics.json");
  for (const char* k : {"dt_expression_rms_extended", "dt_expression_rms_original", "dt_expression_rms_registration_only",
                        "registration_marker_rms", "registration_surface_rms", "registration_surface_max",
                        "registration_rejected_fraction", "fit_identity_spread", "transfer_wrinkle_rms", "transfer_wrinkle_rms_without_subdivision",
                        "temporal_jitter_eq14", "temporal_jitter_eq15", "subdivided_faces", "input_faces",
                        "tensor_roundtrip_kept", "tensor_roundtrip_vertex_rms", "vae_vertex_kept", "vae_vertex_rms",
                        "wen_vertex_kept", "wen_vertex_rms"}) {
    ASSERT_TRUE(m.contains(k)) << k << " " << m;
    EXPECT_TRUE(std::isfinite(m[k].get<double>())) << k;
  }
  EXPECT_GT(m["dt_expression_rms_extended"].get<double>(), 0);
  EXPECT_LT(m["dt_expression_relative_original"].get<double>(), 1.0) << m;  // the expression came over
  // Eq. 11 on a consistent pair beats Sumner's correspondence (the paper's Fig. 5).
  EXPECT_LE(m["dt_expression_relative_extended"].get<double>(), m["dt_expression_relative_original"].get<double>()) << m;
  // Fig. 5 pinned at this budget (no learning in it: the data's reference, subject 0, and the
  // 30-row target), measured 2026-12-24: a change to Eq. 11, Sumner's scheme or the data moves it.
  EXPECT_NEAR(m["dt_expression_relative_extended"].get<double>(), 0.1029, 0.003) << m;
  EXPECT_NEAR(m["dt_expression_relative_original"].get<double>(), 0.1893, 0.003) << m;
  EXPECT_LE(m["registration_surface_rms"].get<double>(), m["registration_surface_max"].get<double>()) << m;
  EXPECT_LT(m["registration_marker_rms"].get<double>(), 0.25) << m;
  EXPECT_GE(m["subdivided_faces"].get<double>(), m["input_faces"].get<double>());
  EXPECT_LE(m["temporal_jitter_eq15"].get<double>(), m["temporal_jitter_eq14"].get<double>()) << m;
  EXPECT_EQ(m["animation_frames"].get<double>(), 11);  // 6 keys held 1 frame, 5 × 1 between
  // 32² maps keep part of the true depth at the vertices (0.3: a texel is
  // wider than a furrow); a two-epoch model keeps less than its maps.
  EXPECT_GT(m["tensor_roundtrip_kept"].get<double>(), 0.2) << m;
  EXPECT_LT(m["tensor_roundtrip_kept"].get<double>(), 1.01) << m;
  EXPECT_LT(m["wen_vertex_kept"].get<double>(), m["tensor_roundtrip_kept"].get<double>()) << m;
  for (const char* f : {"renders_target_coarse.png", "renders_target_wrinkled.png", "maps_target_wrinkled_without_subdivision.png",
                        "maps_target_wrinkled.png", "maps_target_true_wrinkles.png", "renders_reference_wrinkled.png",
                        "renders_animation.png", "renders_reference_wrinkle_maps.png", "renders_target_true_wrinkles_dense.png", "renders_face_regions.png",
                        "expressions/000003.obj", "animation/000010.obj"})
    EXPECT_TRUE(fs::exists(d.path / "O" / f)) << f;
  // The stills at the renderer's default size (1024 pixels high), the video's frames smaller.
  EXPECT_EQ(furrow::test::png_size(d.path / "O" / "renders_target_wrinkled.png").second, 1024);
  EXPECT_LT(furrow::test::png_size(d.path / "O" / "renders_animation.png").second, 1024);
  const std::string avi = furrow::test::read_text(d.path / "O" / "video.avi");
  EXPECT_EQ(avi.substr(0, 4), "RIFF");
  auto b = sh("run " + graph + " --out P --cache c -j 2" + sets, d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  {
    // Held: a range-for over a temporary's member would read freed memory.
    const auto record = read_json(d.path / "P" / "run.json");
    for (auto& n : record["nodes"]) EXPECT_EQ(n["status"], "cached") << n["id"];
  }
  EXPECT_EQ(furrow::test::read_text(d.path / "P" / "video.avi"), avi);
  // The target's own identity for the WEN (the transfer graphs' own_identity):
  // other maps for the same expressions; the reference's identity, the same ones.
  auto own = sh("run " + graph + " --out Q --cache c -j 2" + sets + " --set stills/maps.identity_from_input=true", d.path);
  ASSERT_EQ(own.code, 0) << own.out;
  EXPECT_NE(furrow::test::read_text(d.path / "Q" / "predicted_maps" / "000000.npy"),
            furrow::test::read_text(d.path / "O" / "predicted_maps" / "000000.npy"));
  EXPECT_EQ(furrow::test::read_text(d.path / "P" / "predicted_maps" / "000000.npy"),
            furrow::test::read_text(d.path / "O" / "predicted_maps" / "000000.npy"));
  // furrow diff of the demo and the demo with one var changed: the var, the
  // nodes it reaches, the nodes below them; the learning above is the same.
  auto aged = sh("run " + graph + " --out R --cache c -j 2 --quiet" + sets + " --set age=70", d.path);
  ASSERT_EQ(aged.code, 0) << aged.out;
  const auto diff = sh("diff O R", d.path);
  ASSERT_EQ(diff.code, 0) << diff.out;
  EXPECT_NE(diff.out.find("vars:\n  age: 35 -> 70\n"), std::string::npos) << diff.out;
  EXPECT_NE(diff.out.find("  stills/maps (wen.predict).age: 35 -> 70\n"), std::string::npos) << diff.out;
  EXPECT_NE(diff.out.find("nodes below a change"), std::string::npos) << diff.out;
  EXPECT_NE(diff.out.find("  stills/transfer (transfer.wrinkles)\n"), std::string::npos) << diff.out;
  EXPECT_EQ(diff.out.find("stills/learn/vae "), std::string::npos) << "the learning did not change\n" << diff.out;
  EXPECT_TRUE(fs::exists(d.path / "O_vs_R" / "index.html"));
  // After the demo, the transfer graphs given the same learning vars have no learning to do.
  const std::string learning = " --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32 --set held_out_subjects=1"
                               " --set vae_epochs=2 --set wen_epochs=2";
  for (const char* g : {"transfer.yaml", "animate.yaml", "examples/mesh_target.yaml"}) {
    const auto ex = sh("explain --cache c " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / g).string() + learning, d.path);
    ASSERT_EQ(ex.code, 0) << g << "\n" << ex.out;
    std::istringstream in(ex.out);
    size_t learning_nodes = 0;
    for (std::string line; std::getline(in, line);)
      if (line.find("/learn/") != std::string::npos) {
        ++learning_nodes;
        EXPECT_NE(line.find(" cached "), std::string::npos) << g << ": " << line;
      }
    EXPECT_GT(learning_nodes, 10u) << g;
  }
  // train.yaml computes its own evaluation and pictures, but its VAE and WEN are the demo's.
  const auto train = sh("explain --cache c " + (fs::path(FURROW_SOURCE_DIR) / "graphs" / "train.yaml").string() + learning, d.path);
  ASSERT_EQ(train.code, 0) << train.out;
  for (const char* net : {"learn/vae ", "learn/wen "}) {
    const auto at = train.out.find(std::string("\n") + net);
    ASSERT_NE(at, std::string::npos) << net << "\n" << train.out;
    const std::string line = train.out.substr(at + 1, train.out.find('\n', at + 1) - at - 1);
    EXPECT_NE(line.find(" cached "), std::string::npos) << line;
  }
  // The whole head (lib/target_head.yaml), its landmarks found: nothing
  // flips, Eq. 11 moves it about as much as the donor moves, the pictures are there.
  EXPECT_GT(m["head_landmark_search_fit"].get<double>(), 0.85) << m;
  EXPECT_EQ(m["head_wrinkle_flipped"].get<double>(), 0) << m;
  EXPECT_LT(m["head_expression_dt_flipped_max"].get<double>(), 0.005) << m;
  EXPECT_LT(m["head_expression_dt_max_motion_max"].get<double>(), 1.5 * m["head_expression_dt_driving_motion_max"].get<double>() + 0.1) << m;
  for (const char* f : {"renders_head_wrinkled.png", "maps_head_wrinkled_three_quarter.png", "head_landmarks.png", "head_expressions/000001.obj"})
    EXPECT_TRUE(fs::exists(d.path / "O" / f)) << f;
}

// Eq. 11 and Sumner's scheme on every bundled target with T_e = T_n: the
// reference stays where it is (tests/data/no_expression.yaml), through the
// node and the real loaders. MediaPipe and ICT run where ../shared/data has
// them.
TEST(Cli, NoExpressionLeavesTheReferenceInPlaceOnEveryBundledTarget) {
  TempDir d;
  const fs::path data = furrow::test::shared_data();
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "tests" / "data" / "no_expression.yaml").string();
  struct Case {
    std::string name, sets;
    fs::path needs;
  };
  const std::vector<Case> cases = {
      {"procedural, coarser", "--set target=procedural --set rows=40", {}},
      {"procedural, denser", "--set target=procedural --set rows=110", {}},
      {"mediapipe", "--set target=mediapipe --set mediapipe_file=" + (data / "mediapipe-canonical" / "canonical_face_model.obj").string(),
       data / "mediapipe-canonical" / "canonical_face_model.obj"},
      {"ict", "--set target=ict --set ict_folder=" + (data / "ict-facekit-face").string(), data / "ict-facekit-face"},
  };
  int k = 0;
  for (const Case& c : cases) {
    if (!c.needs.empty() && !fs::exists(c.needs)) {
      std::printf("skipping the %s target: %s not found (see README, Data)\n", c.name.c_str(), c.needs.string().c_str());
      continue;
    }
    const std::string out = "O" + std::to_string(k++);
    auto r = sh("run " + graph + " --out " + out + " --cache c " + c.sets, d.path);
    ASSERT_EQ(r.code, 0) << c.name << "\n" << r.out;
    const auto m = read_json(d.path / out / "metrics.json");
    for (const char* scheme : {"extended_", "original_", "nearest_centroid_"})
      EXPECT_LT(m[std::string(scheme) + "dt_expression_rms"].get<double>(), 1e-4) << c.name << " " << scheme << m;  // cm
  }
  // The other way round, ICT's head region (neck, scalp, ears) onto the
  // procedural face: most of it has nothing to land on, and the run says so.
  if (fs::exists(data / "ict-facekit-face")) {
    d.write("ict_onto_face.yaml", fmt::format(R"(
nodes:
  ict: {{type: face.ict, params: {{folder: {}, identities: 0}}}}
  ict_neutral: {{type: face.instance, in: {{model: ict.model}}}}
  face: {{type: face.procedural, params: {{rows: 40}}}}
  face_neutral: {{type: face.instance, in: {{model: face.model}}}}
  reg:
    type: mesh.register
    in: {{source: ict_neutral.mesh, target: face_neutral.mesh, source_model: ict.model, target_model: face.model}}
outputs:
  m: {{from: reg.metrics}}
)",
                                           (data / "ict-facekit-face").string()));
    auto r = sh("run ict_onto_face.yaml --out W --cache c", d.path);
    ASSERT_EQ(r.code, 0) << r.out;
    const auto m = read_json(d.path / "W" / "metrics.json");
    EXPECT_GT(m["registration_rejected_fraction"].get<double>(), 0.1) << m;
    EXPECT_GT(m["registration_surface_max"].get<double>(), 10 * m["registration_accepted_rms"].get<double>()) << m;
    EXPECT_NE(r.out.find("have no accepted match"), std::string::npos) << r.out;
  }
}

// MediaPipe's canonical face as a target (graphs/lib/target_mediapipe.yaml):
// a bare mesh with 18 of the 68 landmarks (-1 elsewhere) is registered onto
// a procedural face and borrows its expressions; a brow raise lifts
// MediaPipe's brows. Too few marker pairs is an error saying so.
// A target from outside graphs/lib, without copying library graphs: a bare
// mesh with --set target=mesh, target_mesh and target_landmarks, or a
// target graph of one's own with --set target_file. Plugged into the shipped
// transfer.yaml they plan the same computations (the same cache keys) as the
// bundled route they stand in for; a mesh with too few landmarks is refused
// with the reason; an empty target_mesh is refused by validate.
TEST(Cli, AnyMeshOrTargetGraphPlugsIntoTransferBySet) {
  const fs::path obj = furrow::test::shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  if (!fs::exists(obj)) GTEST_SKIP() << "MediaPipe canonical face not found at " << obj << " (see README, Data)";
  furrow::test::TempDir d;
  const fs::path graphs = fs::path(FURROW_SOURCE_DIR) / "graphs";
  auto keys = [&](const std::string& sets) {
    auto r = sh("explain --keys --cache c " + (graphs / "transfer.yaml").string() + " " + sets, d.path);
    EXPECT_EQ(r.code, 0) << sets << "\n" << r.out;
    std::multiset<std::string> out;
    std::istringstream in(r.out);
    for (std::string w; in >> w;)
      if (w.size() >= 16 && w.find_first_not_of("0123456789abcdef") == std::string::npos) out.insert(w);
    return out;
  };
  // MediaPipe's landmark list, as a user would type it.
  const std::string landmarks =
      "[-1,-1,-1,-1,-1,-1,-1,-1,152,-1,-1,-1,-1,-1,-1,-1,-1,70,-1,-1,-1,107,336,-1,-1,-1,300,168,-1,-1,1,-1,-1,2,-1,-1,"
      "33,-1,-1,133,-1,-1,362,-1,-1,263,-1,-1,61,-1,-1,0,-1,-1,291,-1,-1,17,-1,-1,-1,-1,13,-1,-1,-1,14,-1]";
  const std::string as_mesh = "--set target=mesh --set target_mesh=" + obj.string() + " --set 'target_landmarks=" + landmarks + "'";
  const auto bare = keys(as_mesh);
  EXPECT_GT(bare.size(), 80u);
  // One's own target graph, outside the project: here lib/target_mesh.yaml's
  // own text, copied, including the library's piece by its absolute path.
  std::string own = furrow::test::read_text(graphs / "lib" / "target_mesh.yaml");
  const std::string piece = "file: borrowed_expressions.yaml";
  ASSERT_NE(own.find(piece), std::string::npos);
  own.replace(own.find(piece), piece.size(), "file: " + (graphs / "lib" / "borrowed_expressions.yaml").string());
  d.write("my_target.yaml", own);
  EXPECT_EQ(keys("--set target_file=my_target.yaml --set target_mesh=" + obj.string() + " --set 'target_landmarks=" + landmarks + "'"),
            bare);
  EXPECT_EQ(keys("--set target_file=" + (graphs / "lib" / "target_mediapipe.yaml").string()), keys("--set target=mediapipe"));

  // The README's one-command path (graphs/examples/mesh_target.yaml) plans,
  // and with a mesh of one's own as well.
  if (fs::exists(furrow::test::shared_data() / "ict-facekit-face")) {  // its default landmark reference
    auto example = sh("validate " + (graphs / "examples" / "mesh_target.yaml").string(), d.path);
    EXPECT_EQ(example.code, 0) << example.out;
  }
  auto own_mesh = sh("validate " + (graphs / "examples" / "mesh_target.yaml").string() + " --set target_mesh=" + obj.string() +
                         " --set landmark_reference=donor",
                     d.path);
  EXPECT_EQ(own_mesh.code, 0) << own_mesh.out;
  auto none = sh("validate " + (graphs / "transfer.yaml").string() + " --set target=mesh", d.path);
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("param 'file' is required and empty"), std::string::npos) << none.out;
}

// A new user's route: `make demo`, then one command for their own face
// (graphs/transfer.yaml --set target=mesh, graphs/examples/mesh_target.yaml,
// graphs/animate.yaml): each plans the demo's VAE and WEN under the same
// cache keys, so that it reuses the models the demo trained instead of
// training others; and each declares the vars the messages on that route
// name (target_landmarks_loose, landmark_reference, target_landmarks_file,
// target_units, strict), so that the advice can be followed there.
TEST(Cli, TheRoutesForOnesOwnFaceReuseTheDemosModelsAndTakeTheAdvicesVars) {
  furrow::test::TempDir d;
  d.write("face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  const fs::path graphs = fs::path(FURROW_SOURCE_DIR) / "graphs";
  auto learned = [&](const std::string& graph, const std::string& sets) {
    auto r = sh("explain --keys --cache c " + (graphs / graph).string() + " " + sets, d.path);
    EXPECT_EQ(r.code, 0) << graph << "\n" << r.out;
    std::map<std::string, std::string> keys;  // "vae" / "wen" -> key
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      std::istringstream words(line);
      std::string key, node;
      words >> key >> node;
      for (const char* stage : {"vae", "wen"})
        if (node.size() > 10 && node.compare(node.size() - 10, 10, std::string("/learn/") + stage) == 0) keys[stage] = key;
    }
    return keys;
  };
  const std::string mesh = " --set target_mesh=face.obj --set landmark_reference=donor";
  const auto demo = learned("demo.yaml", "");
  ASSERT_EQ(demo.size(), 2u);
  EXPECT_EQ(learned("transfer.yaml", "--set target=mesh" + mesh), demo);
  EXPECT_EQ(learned("animate.yaml", "--set target=mesh" + mesh), demo);
  EXPECT_EQ(learned("examples/mesh_target.yaml", mesh), demo);
  const std::string advice =
      " --set target_landmarks_loose=warn --set target_landmarks_file=face.csv --set target_units=in --set strict=true"
      " --set ict_folder=. --set landmark_reference=auto";
  d.write("face.csv", "-1\n");
  for (const char* g : {"transfer.yaml", "animate.yaml", "examples/mesh_target.yaml"}) {
    auto r = sh("validate " + (graphs / g).string() + (std::string(g).find("examples") == std::string::npos ? " --set target=mesh" : "") + mesh + advice,
                d.path);
    EXPECT_EQ(r.code, 0) << g << "\n" << r.out;
  }
}

// ICT-FaceKit is the user's own copy: where it is missing, the error says
// where to get it and the --set that gives it, and the node's own --set
// reaches it on the graph that was run.
TEST(Cli, AMissingIctFolderSaysWhereToGetItAndHowToGiveIt) {
  furrow::test::TempDir d;
  d.write("ict.yaml", "nodes:\n  reference: {type: face.ict, params: {folder: !path nowhere, identities: 0}}\noutputs:\n  model: reference.model\n");
  const auto r = sh("run ict.yaml --out o --cache c", d.path);
  EXPECT_NE(r.code, 0) << r.out;
  for (const char* said : {"no ICT-FaceKit FaceXModel folder at", "github.com/ICT-VGL/ICT-FaceKit", "--set ict_folder=/path/to/FaceXModel",
                           "--set reference.folder=/path/to/FaceXModel", "--set landmark_reference=donor"})
    EXPECT_NE(r.out.find(said), std::string::npos) << said << "\n" << r.out;
  const fs::path ict = furrow::test::shared_data() / "ict-facekit-face";
  if (!fs::exists(ict / "vertex_indices.json")) GTEST_SKIP() << "the advice itself needs ICT-FaceKit at " << ict << " (see README: Data)";
  const auto advised = sh("run ict.yaml --out o --cache c --set reference.folder=" + ict.string(), d.path);
  EXPECT_EQ(advised.code, 0) << advised.out;
}

// The one-command route's landmark reference (landmark_reference: auto):
// ICT-FaceKit's real face where ict_folder holds it, else the embedded
// procedural face, saying which and why.
TEST(Cli, TheAutomaticLandmarkReferenceIsIctWhereItIsThereElseTheProceduralFace) {
  furrow::test::TempDir d;
  d.write("ref.yaml", "vars:\n  ict_folder: !path nowhere\ninclude:\n  r: {file: " +
                          (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "landmark_reference_auto.yaml").string() +
                          ", vars: {rows: 40}}\noutputs:\n  model: {from: r.model, file: model.json}\n");
  const auto bare = sh("run ref.yaml --out bare --cache c", d.path);
  ASSERT_EQ(bare.code, 0) << bare.out;
  EXPECT_EQ(read_json(d.path / "bare" / "model.json")["name"], "procedural");
  EXPECT_NE(bare.out.find("landmarks are found with the procedural face: no ICT-FaceKit at"), std::string::npos) << bare.out;
  EXPECT_NE(bare.out.find("--set ict_folder="), std::string::npos) << bare.out;
  const fs::path ict = furrow::test::shared_data() / "ict-facekit-face";
  if (!fs::exists(ict / "vertex_indices.json")) GTEST_SKIP() << "ICT-FaceKit not at " << ict << " (see README: Data)";
  const auto real = sh("run ref.yaml --out real --cache c --set ict_folder=" + ict.string(), d.path);
  ASSERT_EQ(real.code, 0) << real.out;
  const auto model = read_json(d.path / "real" / "model.json");
  EXPECT_EQ(model["name"], "ict-facekit");
  EXPECT_EQ(model["vertices"].get<int>(), 9409);
  EXPECT_NE(real.out.find("landmarks are found with ICT-FaceKit's face"), std::string::npos) << real.out;
}

TEST(Cli, MediaPipeTargetBorrowsProceduralExpressions) {
  const fs::path obj = furrow::test::shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  if (!fs::exists(obj)) GTEST_SKIP() << "MediaPipe canonical face not found at " << obj << " (see README, Data)";
  furrow::test::TempDir d;
  d.write("mp.yaml", fmt::format(R"(
include:
  target:
    file: {}
    vars:
      rows: 60
      mediapipe_file: {}
      keyframes: [neutral, browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]
outputs:
  registration: {{from: target.donor_registration}}
  faces: target.faces
)",
                                 (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "target_mediapipe.yaml").string(), obj.string()));
  auto a = sh("run mp.yaml --out A --cache c", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  const auto m = read_json(d.path / "A" / "metrics.json");
  EXPECT_LT(m["registration_marker_rms"].get<double>(), 0.3) << m;   // cm, 18 markers
  // MediaPipe reaches past the procedural face (temples, jaw): measured 6.8%
  // of its vertices float there, up to 2.1 cm off; over all vertices the
  // surface RMS is 0.32 cm; the accepted vertices stay on the surface.
  EXPECT_LT(m["registration_rejected_fraction"].get<double>(), 0.1) << m;
  EXPECT_LT(m["registration_surface_rms"].get<double>(), 0.5) << m;
  EXPECT_LT(m["registration_accepted_rms"].get<double>(), 0.05) << m;
  auto vertex_y = [](const fs::path& file, int index) {
    std::ifstream in(file);
    std::string tag;
    int seen = 0;
    double x, y, z;
    for (std::string line; std::getline(in, line);) {
      std::istringstream ls(line);
      if (ls >> tag && tag == "v" && seen++ == index && ls >> x >> y >> z) return y;
    }
    return std::nan("");
  };
  // MediaPipe 105 and 334: the middle of the right and left brows.
  for (int brow : {105, 334}) {
    const double lift = vertex_y(d.path / "A" / "faces" / "000001.obj", brow) - vertex_y(d.path / "A" / "faces" / "000000.obj", brow);
    EXPECT_GT(lift, 0.2) << "brow vertex " << brow;  // cm
  }
  d.write("few.yaml", fmt::format(R"(
nodes:
  mp: {{type: mesh.load, params: {{file: {}}}}}
  model:
    type: face.from_mesh
    in: {{mesh: mp.mesh}}
    params: {{landmarks: [1, 2, 3, {}]}}
  proc: {{type: face.procedural, params: {{rows: 30}}}}
  n: {{type: face.instance, in: {{model: proc.model}}}}
  reg:
    type: mesh.register
    in: {{source: mp.mesh, target: n.mesh, source_model: model.model, target_model: proc.model}}
outputs:
  m: {{from: reg.metrics}}
)",
                                  obj.string(), [] {
                                    std::string rest;
                                    for (int k = 3; k < 68; ++k) rest += (k > 3 ? ", " : "") + std::string("-1");
                                    return rest;
                                  }()));
  auto b = sh("run few.yaml --out B --cache c", d.path);
  EXPECT_EQ(b.code, 1) << b.out;
  EXPECT_NE(b.out.find("only 3 marker pairs"), std::string::npos) << b.out;
}

// libtorch (0.7 s, 160 MB at start-up) loads only for a graph that names a
// learning node: the dynamic loader's own log says which libraries came in.
// What the dynamic loader says it loaded while furrow ran these arguments in `dir`.
std::string libraries_loaded(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && LD_DEBUG=files " + std::string(FURROW_BIN) + " " + args + " 2>&1";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  if (p) ::pclose(p);
  return out;
}

TEST(Cli, LibtorchLoadsOnlyForAGraphWithLearningNodes) {
  if (!furrow::test::built_with_learning()) GTEST_SKIP() << "built without libtorch";
  TempDir d;
  copy_tour(d.path);
  auto tour = sh("validate tour.yaml", d.path);
  ASSERT_EQ(tour.code, 0) << tour.out;
  auto loaded = [&](const std::string& args) { return libraries_loaded(d.path, args); };
  EXPECT_EQ(loaded("validate tour.yaml").find("libtorch"), std::string::npos) << "the tour has no learning node";
  const std::string demo = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "train.yaml").string();
  EXPECT_NE(loaded("validate " + demo).find("libtorch"), std::string::npos) << "train.yaml trains the VAE";
}

// OpenCV's image codecs and video I/O (GDAL, FFmpeg: about 0.2 s and 245
// libraries) load only for a graph that writes or decodes video; PNG
// exports and the run page's thumbnails do without them.
TEST(Cli, VideoIoLoadsOnlyForAGraphWithVideoNodes) {
  TempDir d;
  copy_tour(d.path);
  for (const char* args : {"validate tour.yaml", "run tour.yaml --out o --cache c --set frames=3 --set size=32"}) {
    const std::string out = libraries_loaded(d.path, args);
    EXPECT_NE(out.find("libopencv_core"), std::string::npos) << args << ": the loader's log is not what this test reads";
    EXPECT_EQ(out.find("libopencv_videoio"), std::string::npos) << args;
    EXPECT_EQ(out.find("libopencv_imgcodecs"), std::string::npos) << args;
  }
  int pngs = 0, thumbs = 0;
  for (const auto& e : fs::recursive_directory_iterator(d.path / "o")) {
    pngs += e.path().extension() == ".png" && e.path().parent_path().filename() == "detail";
    thumbs += e.path().extension() == ".jpg" && e.path().string().find("/thumbs/") != std::string::npos;
  }
  EXPECT_EQ(pngs, 2 * 3) << "each variant's 3 detail frames as PNG";
  EXPECT_EQ(thumbs, 2 * 3) << "with a thumbnail each";
  const std::string dataset = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
  EXPECT_NE(libraries_loaded(d.path, "validate " + dataset).find("libopencv_videoio"), std::string::npos)
      << "dataset.yaml synthesizes captures (video)";
}
