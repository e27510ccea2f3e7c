// vae.train and wen.train with `ranks`, through the furrow command as a
// user runs them: the ranks are child processes of the run, meet through
// the node's work folder, and give one model; a rank that dies fails the
// node naming it, and the rerun resumes from the last checkpoint to the
// model an uninterrupted run gives.
#include <chrono>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "ranks_graph.h"
#include "run_furrow.h"
#include "test_support.h"

using furrow::test::read_json;
using furrow::test::read_text;
using furrow::test::sh;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

// The first file under `root` with this name (a rank's files lie in the
// node's work folder, under a key the test does not compute).
fs::path find_file(const fs::path& root, const std::string& name) {
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root, ec), end; it != end; it.increment(ec))
    if (it->path().filename() == name) return it->path();
  return {};
}

// The vae node's key in `furrow explain --keys` ("KEY  vae  status").
std::string vae_key(const std::string& explain) {
  std::istringstream lines(explain);
  for (std::string line; std::getline(lines, line);)
    if (line.size() > 36 && line.compare(32, 6, "  vae ") == 0) return line.substr(0, 32);
  return "";
}

}  // namespace

TEST(Ranks, TwoRanksOfVaeTrainGiveOneModelOnEveryRunAndSayWhereTheyRan) {
  TempDir d;
  d.write("g.yaml", furrow::test::ranks_graph(4));
  const auto a = sh("run g.yaml --cache c1 --out A --jobs 2 --set ranks=2", d.path);
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("2 ranks, 1 thread(s) each"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("rank 1 on "), std::string::npos) << a.out;    // where each rank ran
  EXPECT_NE(a.out.find("(all-reduce "), std::string::npos) << a.out;  // every rank's epoch time and its share
  const auto b = sh("run g.yaml --cache c2 --out B --jobs 2 --set ranks=2", d.path);
  ASSERT_EQ(b.code, 0) << b.out;
  // Two runs with the same seed and rank count: one model, to the byte.
  EXPECT_EQ(read_text(d.path / "A" / "model.weights"), read_text(d.path / "B" / "model.weights"));
  const double share = read_json(d.path / "A" / "metrics.json")["vae_allreduce_share"];
  EXPECT_GT(share, 0);
  EXPECT_LT(share, 1);
  // One process: the same training but for floating-point order (the
  // whole batch's statistics and draws on every rank), under a key of its own.
  const auto one = sh("run g.yaml --cache c1 --out O --jobs 2", d.path);
  ASSERT_EQ(one.code, 0) << one.out;
  const auto ranked = read_json(d.path / "A" / "metrics.json"), alone = read_json(d.path / "O" / "metrics.json");
  EXPECT_NEAR(ranked["vae_train_loss"].get<double>(), alone["vae_train_loss"].get<double>(), 1e-4 * alone["vae_train_loss"].get<double>());
  EXPECT_FALSE(alone.contains("vae_allreduce_share"));
  const std::string key = vae_key(sh("explain g.yaml --keys", d.path).out),
                    ranked_key = vae_key(sh("explain g.yaml --keys --set ranks=2", d.path).out);
  EXPECT_EQ(key.size(), 32u);
  EXPECT_NE(key, ranked_key);
}

TEST(Ranks, AKilledRankFailsTheNodeNamingItAndTheRerunResumesToTheUninterruptedModel) {
  TempDir d;
  d.write("g.yaml", furrow::test::ranks_graph(60));
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(d.path.c_str()) != 0) _exit(99);
    int fd = open("first.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    execl(FURROW_BIN, FURROW_BIN, "run", "g.yaml", "--cache", "c", "--out", "A", "--jobs", "2", "--set", "ranks=2", (char*)nullptr);
    _exit(98);
  }
  // Kill rank 1 once rank 0 has written a checkpoint (not after a fixed
  // time: the start-up, which loads libtorch, varies with the load).
  fs::path checkpoint, placement;
  for (int i = 0; i < 1200 && checkpoint.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    checkpoint = find_file(d.path / "c", "vae.ckpt");
  }
  ASSERT_FALSE(checkpoint.empty()) << read_text(d.path / "first.log");
  placement = find_file(checkpoint.parent_path() / "ranks", "rank_1.json");  // in this attempt's folder, ranks/HOST-PID-N
  ASSERT_EQ(placement.parent_path().parent_path(), checkpoint.parent_path() / "ranks") << placement;
  ASSERT_TRUE(fs::exists(placement)) << read_text(d.path / "first.log");
  const pid_t rank1 = read_json(placement)["pid"].get<int>();
  ASSERT_EQ(kill(rank1, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string first = read_text(d.path / "first.log");
  ASSERT_TRUE(WIFEXITED(status)) << first;
  EXPECT_EQ(WEXITSTATUS(status), 1) << first;
  EXPECT_NE(first.find("rank 1 was killed by signal 9"), std::string::npos) << first;

  const auto rerun = sh("run g.yaml --cache c --out B --jobs 2 --set ranks=2", d.path);
  ASSERT_EQ(rerun.code, 0) << rerun.out;
  EXPECT_NE(rerun.out.find("resumed from the checkpoint after epoch"), std::string::npos) << rerun.out;
  const auto whole = sh("run g.yaml --cache fresh --out C --jobs 2 --set ranks=2", d.path);
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_EQ(read_text(d.path / "B" / "model.weights"), read_text(d.path / "C" / "model.weights"));
}
