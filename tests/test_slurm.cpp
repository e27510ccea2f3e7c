// --executor slurm on a real (one-node) Slurm cluster that each test
// process starts and stops itself (scripts/local-slurm.sh, its own state
// folder and ports), and --shard, which needs no cluster: the results must
// be those of a local run, byte for byte; a cancelled task and a failing
// frame must leave a cache the next run resumes from, and run.json must say
// what happened where.
#include <chrono>
#include <fstream>
#include <gtest/gtest.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <signal.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "ranks_graph.h"
#include "run_furrow.h"
#include "sshfs_mounts.h"
#include "test_support.h"

using furrow::test::read_json;
using furrow::test::read_text;
using furrow::test::sh;
using furrow::test::TempDir;
using furrow::test::copy_tour;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string test_plugin() { return std::string(FURROW_TEST_PLUGINS) + "/furrow_test_nodes.so"; }
fs::path script() { return fs::path(FURROW_SOURCE_DIR) / "scripts" / "local-slurm.sh"; }

// Every exported file of a run folder but the records that name the run
// (run.json, provenance) and the Slurm folder, by path relative to it.
std::map<std::string, std::string> exported(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    // The record and the run page hold times and hosts; the exports must not.
    if (rel == "run.json" || rel == "graph.dot" || rel == "graph_views.json" || rel == "index.html" || rel.rfind("report/", 0) == 0 || rel.rfind("slurm/", 0) == 0 ||
        rel.find(".provenance.json") != std::string::npos)
      continue;
    out[rel] = read_text(e.path());
  }
  return out;
}

// The Slurm run's exports are the local run's (more than `at_least` files), each named where not.
void expect_same_exports(const fs::path& local, const fs::path& slurm, size_t at_least) {
  const auto a = exported(local), b = exported(slurm);
  EXPECT_GT(a.size(), at_least);
  EXPECT_EQ(a.size(), b.size());
  for (auto& [rel, bytes] : a) {
    ASSERT_TRUE(b.count(rel)) << rel << " missing from the Slurm run";
    EXPECT_TRUE(b.at(rel) == bytes) << rel << " differs";
  }
}

const nlohmann::json* node_record(const nlohmann::json& run, const std::string& id_prefix) {
  for (auto& n : run["nodes"])
    if (n["id"].get<std::string>().rfind(id_prefix, 0) == 0) return &n;
  return nullptr;
}

// The local cluster, started once per test process with its own folder and
// ports (ctest runs test processes side by side), stopped by its pids.
class LocalSlurm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("furrow-slurm-test-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const int port = 20000 + 2 * int(::getpid() % 10000);
    env_ = "FURROW_SLURM_DIR='" + dir_.string() + "' FURROW_SLURM_PORT=" + std::to_string(port);
    const int rc = std::system((env_ + " '" + script().string() + "' start > '" + dir_.string() + ".log' 2>&1").c_str());
    up_ = WIFEXITED(rc) && WEXITSTATUS(rc) == 0;
    why_ = read_text(dir_.string() + ".log");
    // Exit 3: the packages are not there (or not root). Anything else is a
    // cluster that should have started and did not: a failure, not a skip.
    not_here_ = WIFEXITED(rc) && WEXITSTATUS(rc) == 3;
    if (up_) ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
  }
  static void TearDownTestSuite() {
    std::system((env_ + " '" + script().string() + "' stop > /dev/null 2>&1").c_str());
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove(dir_.string() + ".log", ec);
  }
  void SetUp() override {
    if (!up_ && not_here_) GTEST_SKIP() << "Slurm cannot run here (make deps installs slurmctld, slurmd, slurm-client, munge): " << why_;
    if (!up_) FAIL() << "scripts/local-slurm.sh start failed: " << why_;
  }
  static inline fs::path dir_;
  static inline std::string env_, why_;
  static inline bool up_ = false, not_here_ = false;
};

// A furrow command in the background, for what a test does while it runs.
struct Background {
  pid_t pid = -1;
  fs::path log;
  Background(const std::string& args, const fs::path& dir) : log(dir / "bg.log") {
    const std::string cmd = "cd '" + dir.string() + "' && exec " + std::string(FURROW_BIN) + " " + args + " > '" + log.string() + "' 2>&1";
    pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
      _exit(127);
    }
  }
  int wait() {
    int st = 0;
    waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
};

std::string squeue_line(const std::string& id) {
  const std::string out = fs::temp_directory_path() / ("sq-" + std::to_string(::getpid()));
  std::system(("squeue -h -r --states=all --jobs=" + id + " -o '%i|%T' > '" + out + "' 2>/dev/null").c_str());
  std::string text = read_text(out);
  fs::remove(out);
  return text;
}

}  // namespace

TEST_F(LocalSlurm, AFrameGraphRunsAsJobArraysAndGivesTheLocalRunsFiles) {
  TempDir d;
  copy_tour(d.path);
  auto local = sh("run tour.yaml --out L --cache cl --set size=32 -j 2", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  auto slurm = sh("run tour.yaml --out S --cache cs --set size=32 --executor slurm --frames-per-task 16 --poll 0.2", d.path);
  ASSERT_EQ(slurm.code, 0) << slurm.out;
  EXPECT_NE(slurm.out.find("submitted"), std::string::npos) << slurm.out;

  // Byte-identical metrics.json and exported files.
  EXPECT_EQ(read_text(d.path / "S" / "metrics.json"), read_text(d.path / "L" / "metrics.json"));
  expect_same_exports(d.path / "L", d.path / "S", 5);

  // run.json: the executor, and per node its job, tasks, hosts and seconds;
  // the 48 frames of each foreach node went to 3 array tasks.
  auto run = read_json(d.path / "S" / "run.json");
  EXPECT_EQ(run["run"]["executor"], "slurm");
  EXPECT_EQ(run["run"]["status"], "ok");
  const auto* noise = node_record(run, "gen/noise");
  ASSERT_NE(noise, nullptr);
  EXPECT_EQ((*noise)["status"], "computed");
  EXPECT_EQ((*noise)["frames"], 48);
  ASSERT_TRUE(noise->contains("slurm")) << noise->dump(2);
  const auto& tasks = (*noise)["slurm"]["tasks"];
  ASSERT_EQ(tasks.size(), 3u) << noise->dump(2);
  std::set<std::string> ids;
  for (auto& t : tasks) {
    EXPECT_EQ(t["state"], "done");
    EXPECT_FALSE(t["host"].get<std::string>().empty());
    EXPECT_GE(t["seconds"].get<double>(), 0.0);
    ids.insert(t["id"].get<std::string>());
  }
  EXPECT_EQ(ids.size(), 3u);
  for (auto& n : run["nodes"]) EXPECT_TRUE(n.contains("slurm")) << n["id"] << " has no Slurm job";

  // Again: everything is cached, nothing is submitted.
  auto again = sh("run tour.yaml --out S --cache cs --set size=32 --executor slurm --poll 0.2", d.path);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;
}

// The same with the cache on sshfs (FUSE over SFTP, scripts/local-sshfs.sh),
// a filesystem like the network ones clusters share: the array tasks write
// their frames there, and the result is a local run's, byte for byte.
TEST_F(LocalSlurm, JobsWithTheCacheOnSshfsGiveTheLocalRunsFiles) {
  furrow::test::SshfsMounts mounts({"mnt1"});
  if (mounts.not_here) GTEST_SKIP() << "no FUSE filesystem to try here (make deps installs sshfs, openssh-sftp-server): " << mounts.why;
  ASSERT_TRUE(mounts.up) << "scripts/local-sshfs.sh start failed: " << mounts.why;
  const fs::path cache = mounts.mount("mnt1") / "cache";
  std::cout << "the cache's filesystem: " << furrow::test::SshfsMounts::filesystem_of(mounts.mount("mnt1")) << "\n";
  TempDir d;
  copy_tour(d.path);
  auto local = sh("run tour.yaml --out L --cache cl --set size=32 -j 2", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  auto slurm =
      sh("run tour.yaml --out S --cache '" + cache.string() + "' --set size=32 --executor slurm --frames-per-task 16 --poll 0.2", d.path);
  ASSERT_EQ(slurm.code, 0) << slurm.out;
  EXPECT_NE(slurm.out.find("submitted"), std::string::npos) << slurm.out;
  expect_same_exports(d.path / "L", d.path / "S", 5);
  auto run = read_json(d.path / "S" / "run.json");
  EXPECT_EQ(run["run"]["status"], "ok");
  EXPECT_EQ((*node_record(run, "gen/noise"))["slurm"]["tasks"].size(), 3u);
  auto again = sh("run tour.yaml --out S --cache '" + cache.string() + "' --set size=32 --executor slurm --poll 0.2", d.path);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("nothing to submit"), std::string::npos) << again.out;
}

// The animation of graphs/animate.yaml (capture, fit, VAE and WEN training,
// reference deformation, subdivision, Eq. 14 and 15 transfer, renders and a
// video) at a tiny budget: 90 plan nodes, its foreach nodes as arrays of 3
// tasks; the same bytes as a local run.
TEST_F(LocalSlurm, TheAnimationAtATinyBudgetGivesTheLocalRunsFiles) {
  if (!furrow::test::built_with_learning()) GTEST_SKIP() << "built without libtorch: no VAE/WEN nodes";
  TempDir d;
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "animate.yaml").string();
  const std::string sets = " --set subjects=2 --set seconds=6 --set model_subjects=6 --set map_size=32 --set vae_epochs=1 --set held_out_subjects=1"
                           " --set wen_epochs=20 --set transition=1 --set hold=1 --set render_width=64 --set render_height=80"
                           " --set target_rows=24";
  auto local = sh("run " + graph + sets + " --out L --cache cl -j 2 --quiet", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  auto slurm = sh("run " + graph + sets + " --out S --cache cs --executor slurm --frames-per-task 4 --poll 0.3 --quiet", d.path);
  ASSERT_EQ(slurm.code, 0) << slurm.out;
  EXPECT_EQ(read_text(d.path / "S" / "metrics.json"), read_text(d.path / "L" / "metrics.json"));
  const auto a = exported(d.path / "L"), b = exported(d.path / "S");
  EXPECT_GT(a.size(), 20u);
  EXPECT_TRUE(a == b) << a.size() << " local files, " << b.size() << " from Slurm";
  auto run = read_json(d.path / "S" / "run.json");
  size_t arrays = 0;
  for (auto& n : run["nodes"])
    if (n.contains("slurm") && n["slurm"]["tasks"].size() >= 3) ++arrays;
  EXPECT_GE(arrays, 5u) << "the per-frame stages ran as arrays of at least 3 tasks";
}

TEST_F(LocalSlurm, ACancelledArrayTaskIsResumedFrameByFrame) {
  TempDir d;
  d.write("g.yaml", R"(
nodes:
  n: {type: test.count_up, params: {count: 12}}
  slow: {type: test.sleep, foreach: x, in: {x: n.values}, params: {seconds: 0.5}}
  total: {type: seq.slice, in: {frames: slow.y}, params: {stop: 100}}
outputs:
  values: total.frames
)");
  const std::string common = "--plugin " + test_plugin() + " --cache c";
  Background submit("run g.yaml --out S " + common + " --executor slurm --frames-per-task 4 --poll 0.2", d.path);
  // Wait for the array's task 1 to have started, then cancel that task alone.
  std::string array_id, task, seen;
  for (int i = 0; i < 600 && task.empty(); ++i) {
    std::this_thread::sleep_for(100ms);
    if (array_id.empty() && fs::exists(d.path / "S/slurm/submission.json")) {
      try {
        const auto sub = read_json(d.path / "S/slurm/submission.json");  // kept: a loop over a temporary's member dangles
        for (auto& j : sub["jobs"])
          if (j["name"] == "slow") array_id = j["id"];
      } catch (...) {
      }
    }
    if (!array_id.empty() && (seen = squeue_line(array_id + "_1")).find("RUNNING") != std::string::npos) task = array_id + "_1";
  }
  ASSERT_FALSE(task.empty()) << "array " << array_id << ", squeue: " << seen << "\n" << read_text(submit.log);
  std::this_thread::sleep_for(1200ms);  // a frame or two of it done
  ASSERT_EQ(std::system(("scancel " + task).c_str()), 0);
  EXPECT_EQ(submit.wait(), 1) << read_text(submit.log);
  auto failed = read_json(d.path / "S" / "run.json");
  EXPECT_EQ(failed["run"]["status"], "failed");
  const auto* slow = node_record(failed, "slow");
  ASSERT_NE(slow, nullptr);
  EXPECT_EQ((*slow)["status"], "failed") << slow->dump(2);
  EXPECT_NE((*slow)["error"].get<std::string>().find(task), std::string::npos) << slow->dump(2);
  EXPECT_EQ((*node_record(failed, "total"))["status"], "skipped");

  // Rerun: only the missing frames compute; the result is a local run's.
  auto rerun = sh("run g.yaml --out S " + common + " --executor slurm --frames-per-task 4 --poll 0.2", d.path);
  ASSERT_EQ(rerun.code, 0) << rerun.out;
  auto ok = read_json(d.path / "S" / "run.json");
  const auto* again = node_record(ok, "slow");
  ASSERT_NE(again, nullptr);
  EXPECT_GE((*again)["frames_reused"].get<int>(), 1) << again->dump(2);
  EXPECT_LT((*again)["frames_reused"].get<int>(), 12) << again->dump(2);
  auto local = sh("run g.yaml --out L --plugin " + test_plugin() + " --cache cl", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  EXPECT_EQ(exported(d.path / "S"), exported(d.path / "L"));
  EXPECT_EQ(exported(d.path / "L").size(), 12u);
}

TEST_F(LocalSlurm, AFailingFrameNamesTheNodeTheFrameAndTheError) {
  TempDir d;
  d.write("g.yaml", R"(
nodes:
  n: {type: test.count_up, params: {count: 12}}
  bad: {type: test.fail, foreach: x, in: {x: n.values}, params: {frame: 5}}
  total: {type: seq.slice, in: {frames: bad.y}, params: {stop: 100}}
outputs:
  values: total.frames
)");
  auto r = sh("run g.yaml --out S --plugin " + test_plugin() + " --cache c --executor slurm --frames-per-task 4 --poll 0.2", d.path);
  EXPECT_EQ(r.code, 1) << r.out;
  auto run = read_json(d.path / "S" / "run.json");
  const auto* bad = node_record(run, "bad");
  ASSERT_NE(bad, nullptr);
  EXPECT_EQ((*bad)["status"], "failed");
  const std::string err = (*bad)["error"];
  EXPECT_NE(err.find("frame 5"), std::string::npos) << err;
  EXPECT_NE(err.find("deliberate failure"), std::string::npos) << err;
  EXPECT_NE(err.find("_1"), std::string::npos) << "the array task that ran frame 5: " << err;
  EXPECT_NE((*bad)["log_tail"].get<std::string>().find("deliberate failure"), std::string::npos) << bad->dump(2);
  EXPECT_EQ((*node_record(run, "total"))["status"], "skipped");
  EXPECT_NE(r.out.find("frame 5"), std::string::npos) << r.out;
}

TEST_F(LocalSlurm, ADetachedRunIsFollowedByStatusAndExportedByAPlainRun) {
  TempDir d;
  d.write("g.yaml", R"(
nodes:
  n: {type: test.count_up, params: {count: 8}}
  slow: {type: test.sleep, foreach: x, in: {x: n.values}, params: {seconds: 1.0}}
  total: {type: seq.slice, in: {frames: slow.y}, params: {stop: 100}}
outputs:
  values: total.frames
)");
  const std::string common = "g.yaml --plugin " + test_plugin();
  auto sub = sh("run " + common + " --out S --cache c --executor slurm --frames-per-task 4 --detach", d.path);
  ASSERT_EQ(sub.code, 0) << sub.out;
  EXPECT_NE(sub.out.find("furrow status"), std::string::npos) << sub.out;
  auto st = sh("status S", d.path);
  EXPECT_EQ(st.code, 0) << st.out;
  EXPECT_NE(st.out.find("slow"), std::string::npos) << st.out;
  // A plain run into the folder follows the jobs (4 s of frames a task), then exports.
  auto fin = sh("run " + common + " --out S --cache c --poll 0.2", d.path);
  ASSERT_EQ(fin.code, 0) << fin.out;
  EXPECT_NE(fin.out.find("attaching"), std::string::npos) << fin.out;
  auto local = sh("run " + common + " --out L --cache cl", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  EXPECT_EQ(exported(d.path / "S"), exported(d.path / "L"));
  EXPECT_EQ(exported(d.path / "L").size(), 8u);
  auto done = sh("status S", d.path);
  EXPECT_NE(done.out.find("tasks done"), std::string::npos) << done.out;
  EXPECT_EQ(sh("status L", d.path).code, 2) << "a folder without a submission";
}

TEST_F(LocalSlurm, CtrlCOfTheSubmitterCancelsItsJobsAndExits130) {
  TempDir d;
  d.write("g.yaml", R"(
nodes:
  n: {type: test.count_up, params: {count: 8}}
  slow: {type: test.sleep, foreach: x, in: {x: n.values}, params: {seconds: 2.0}}
outputs:
  values: slow.y
)");
  Background submit("run g.yaml --out S --plugin " + test_plugin() + " --cache c --executor slurm --frames-per-task 2 --poll 0.2", d.path);
  std::vector<std::string> ids;
  for (int i = 0; i < 300 && ids.size() < 2; ++i) {
    std::this_thread::sleep_for(100ms);
    try {
      const auto sub = read_json(d.path / "S/slurm/submission.json");
      ids.clear();
      for (auto& j : sub["jobs"]) ids.push_back(j["id"]);
    } catch (...) {
    }
  }
  ASSERT_EQ(ids.size(), 2u) << read_text(submit.log);
  std::this_thread::sleep_for(1500ms);
  ::kill(submit.pid, SIGINT);
  EXPECT_EQ(submit.wait(), 130) << read_text(submit.log);
  // None of its jobs is left queued or running.
  for (int i = 0; i < 50; ++i) {
    std::string left;
    for (auto& id : ids) left += squeue_line(id);
    if (left.find("PENDING") == std::string::npos && left.find("RUNNING") == std::string::npos) break;
    std::this_thread::sleep_for(200ms);
    ASSERT_LT(i, 49) << "still queued or running after Ctrl-C: " << left;
  }
  EXPECT_NE(read_text(submit.log).find("scancel " + ids[0]), std::string::npos) << read_text(submit.log);
  EXPECT_EQ(read_json(d.path / "S" / "run.json")["run"]["status"], "interrupted");
}

// vae.train with 2 ranks as one job of 2 Slurm tasks (the batch script's
// process rank 0, srun's task rank 1): the model of 2 local ranks, to the
// byte, and the job's record in run.json says where each rank ran.
TEST_F(LocalSlurm, VaeTrainWithTwoTasksGivesTheModelOfTwoLocalRanks) {
  if (!furrow::test::built_with_learning()) GTEST_SKIP() << "built without libtorch: no VAE/WEN nodes";
  TempDir d;
  d.write("g.yaml", furrow::test::ranks_graph(4));
  const auto local = sh("run g.yaml --out L --cache cl --jobs 2 --set ranks=2", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  const auto slurm = sh("run g.yaml --out S --cache cs --set ranks=2 --executor slurm --poll 0.2", d.path);
  ASSERT_EQ(slurm.code, 0) << slurm.out;
  EXPECT_EQ(read_text(d.path / "S" / "model.weights"), read_text(d.path / "L" / "model.weights"));
  const auto run = read_json(d.path / "S" / "run.json");
  const auto* vae = node_record(run, "vae");
  ASSERT_NE(vae, nullptr);
  ASSERT_EQ((*vae)["slurm"]["tasks"].size(), 1u) << vae->dump(2);
  const auto& ranks = (*vae)["slurm"]["tasks"][0]["ranks"];
  ASSERT_EQ(ranks.size(), 2u) << vae->dump(2);
  EXPECT_EQ(ranks[1].get<std::string>().rfind("rank 1 on ", 0), 0u) << vae->dump(2);
  // The job asked Slurm for a task per rank.
  bool two_tasks = false;
  for (auto& e : fs::recursive_directory_iterator(d.path / "S" / "slurm" / "logs"))
    two_tasks = two_tasks || read_text(e.path()).find("2 ranks, 1 thread(s) each: rank 0 here, the others by srun") != std::string::npos;
  EXPECT_TRUE(two_tasks);
}

TEST(Shard, ShardsOnOneCacheThenAGatheringRunGiveTheLocalRunsFiles) {
  TempDir d;
  copy_tour(d.path);
  Background s0("run tour.yaml --cache c --set size=32 --shard 0/3 --frames-per-task 4 -j 1", d.path);
  auto s1 = sh("run tour.yaml --cache c --set size=32 --shard 1/3 --frames-per-task 4 -j 1", d.path);
  auto s2 = sh("run tour.yaml --cache c --set size=32 --shard 2/3 --frames-per-task 4 -j 1", d.path);
  EXPECT_EQ(s0.wait(), 0) << read_text(s0.log);
  ASSERT_EQ(s1.code, 0) << s1.out;
  ASSERT_EQ(s2.code, 0) << s2.out;
  EXPECT_FALSE(fs::exists(d.path / "out")) << "a shard exports nothing";
  auto gather = sh("run tour.yaml --out G --cache c --set size=32", d.path);
  ASSERT_EQ(gather.code, 0) << gather.out;
  // The shards computed every frame of the first foreach: the gathering run reused them all.
  auto run = read_json(d.path / "G" / "run.json");
  const auto* noise = node_record(run, "gen/noise");
  ASSERT_NE(noise, nullptr);
  EXPECT_TRUE((*noise)["status"] == "cached" || (*noise)["frames_reused"] == 48) << noise->dump(2);
  auto local = sh("run tour.yaml --out L --cache cl --set size=32", d.path);
  ASSERT_EQ(local.code, 0) << local.out;
  EXPECT_EQ(exported(d.path / "G"), exported(d.path / "L"));
  auto bad = sh("run tour.yaml --cache c --shard 3/3", d.path);
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--shard '3/3'"), std::string::npos) << bad.out;
}
