// The cache on a filesystem that behaves like a remote one: a folder served
// by OpenSSH's sftp-server and mounted twice with sshfs (FUSE), by
// scripts/local-sshfs.sh. This machine's kernel has FUSE and no NFS; each
// test prints the filesystem it used. On one mount (one client) the per-key
// flock holds, as on NFS with its lock manager; across the two mounts it
// does not, as on sshfs between machines or NFS without locks: there two
// runs may compute one node at once, which must cost duplicate work and
// never a failed run or a wrong entry. Without sshfs, sftp-server or
// /dev/fuse the tests skip, saying so.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "run_furrow.h"
#include "sshfs_mounts.h"
#include "test_support.h"

using furrow::test::read_json;
using furrow::test::read_text;
using furrow::test::sh;
using furrow::test::SshfsMounts;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kGraph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "dataset.yaml").string();
// The dataset graph shrunk (7 s alone): captures written to a work folder,
// a face fit, maps, renders.
const std::string kSets = " --set subjects=1 --set seconds=1.5 --set model_subjects=5 --set map_size=64";
const char* const kOutputs[] = {"metrics.json", "renders_coarse.png", "renders_displacement.png", "renders_expression_wrinkles.png"};

class NetworkCache : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mounts_ = new SshfsMounts({"mnt1", "mnt2"});
    if (mounts_->up) std::cout << "the cache's filesystem: " << SshfsMounts::filesystem_of(mounts_->mount("mnt1")) << " and "
                               << SshfsMounts::filesystem_of(mounts_->mount("mnt2")) << ", one folder served by sftp-server\n";
  }
  static void TearDownTestSuite() {
    delete mounts_;
    mounts_ = nullptr;
  }
  void SetUp() override {
    if (mounts_->not_here) GTEST_SKIP() << "no FUSE filesystem to try here (make deps installs sshfs, openssh-sftp-server): " << mounts_->why;
    ASSERT_TRUE(mounts_->up) << "scripts/local-sshfs.sh start failed: " << mounts_->why;
    auto alone = sh("run " + kGraph + " --out alone --cache solo -j 1 -q" + kSets, d_.path);
    ASSERT_EQ(alone.code, 0) << alone.out;
  }
  // `furrow run`s at once, one per cache folder given; each one's exit code
  // and log come back in the same order.
  std::vector<furrow::test::Result> at_once(const std::vector<fs::path>& caches, const std::string& tag) const {
    std::string cmd = "cd '" + d_.path.string() + "' || exit 1; ";
    for (size_t k = 0; k < caches.size(); ++k) {
      const std::string t = tag + std::to_string(k);
      cmd += "(" + std::string(FURROW_BIN) + " run " + kGraph + " --out O" + t + " --cache '" + caches[k].string() + "' -j 1" + kSets +
             " > log" + t + " 2>&1; echo $? > rc" + t + ") & ";
    }
    EXPECT_EQ(std::system((cmd + "wait").c_str()), 0);
    std::vector<furrow::test::Result> out;
    for (size_t k = 0; k < caches.size(); ++k) {
      const std::string t = tag + std::to_string(k);
      out.push_back({std::stoi("0" + read_text(d_.path / ("rc" + t))), read_text(d_.path / ("log" + t))});
    }
    return out;
  }
  // Run `tag`'s outputs against the run alone's, byte for byte.
  void expect_outputs_of_alone(const std::string& run) const {
    for (const char* f : kOutputs) EXPECT_EQ(read_text(d_.path / run / f), read_text(d_.path / "alone" / f)) << run << ": " << f;
  }
  static inline SshfsMounts* mounts_ = nullptr;
  TempDir d_;
};

// The capture node's work folders under a cache: attempts/ holds the ones in progress.
size_t attempts_left(const fs::path& cache) {
  size_t n = 0;
  std::error_code ec;
  for (auto& w : fs::directory_iterator(cache / "work", ec)) n += size_t(std::distance(fs::directory_iterator(w.path() / "attempts", ec), {}));
  return n;
}

// Whether a run's summary table says a node of type `type` was computed.
bool computed(const std::string& log, const std::string& type) {
  for (size_t at = log.find(" " + type + " "); at != std::string::npos; at = log.find(" " + type + " ", at + 1)) {
    const size_t end = log.find('\n', at);
    if (log.substr(at, end - at).find(" computed ") != std::string::npos) return true;
  }
  return false;
}

}  // namespace

// Four cold runs at once on one client, six times: 24 of 24 exit 0 with a
// run alone's outputs, and a later run on that cache is all cached.
TEST_F(NetworkCache, TwentyFourConcurrentColdRunsOnOneClientAreIdentical) {
  int identical = 0;
  for (int round = 0; round < 6; ++round) {
    const fs::path cache = mounts_->mount("mnt1") / ("one" + std::to_string(round));
    const auto runs = at_once({cache, cache, cache, cache}, "one" + std::to_string(round) + "_");
    for (size_t k = 0; k < runs.size(); ++k) {
      EXPECT_EQ(runs[k].code, 0) << "round " << round << " run " << k << ":\n" << runs[k].out;
      expect_outputs_of_alone("Oone" + std::to_string(round) + "_" + std::to_string(k));
      identical += runs[k].code == 0;
    }
    auto again = sh("run " + kGraph + " --out A --cache '" + cache.string() + "' -j 1" + kSets, d_.path);
    ASSERT_EQ(again.code, 0) << again.out;
    EXPECT_NE(again.out.find("28 nodes: 28 cached"), std::string::npos) << again.out;
  }
  std::cout << identical << " of 24 concurrent cold runs on " << SshfsMounts::filesystem_of(mounts_->mount("mnt1"))
            << " exited 0 with the outputs of a run alone\n";
}

// Two clients without locks between them (two mounts of one folder), two
// runs on each, at once, three times: every run exits 0 with a run alone's
// outputs, and each client then finds everything cached. Before attempt
// folders (base/io/attempt_folder.h) 9 of 12 such runs failed: both clients
// wrote capture.synthesize's captures.partial, and one moved the folder a
// reader on the other was in.
TEST_F(NetworkCache, TwoClientsWithoutSharedLocksCostDuplicateWorkNeverAFailureOrAWrongEntry) {
  size_t computed_twice = 0;
  for (int round = 0; round < 3; ++round) {
    const std::string name = "two" + std::to_string(round);
    const fs::path c1 = mounts_->mount("mnt1") / name, c2 = mounts_->mount("mnt2") / name;
    const auto runs = at_once({c1, c2, c1, c2}, name + "_");
    size_t captured = 0;
    for (size_t k = 0; k < runs.size(); ++k) {
      EXPECT_EQ(runs[k].code, 0) << "round " << round << " run " << k << ":\n" << runs[k].out;
      expect_outputs_of_alone("O" + name + "_" + std::to_string(k));
      captured += computed(runs[k].out, "capture.synthesize");
    }
    EXPECT_GE(captured, 1u);
    computed_twice += captured > 1;
    EXPECT_EQ(attempts_left(mounts_->served() / name), 0u) << "an attempt's folder stayed after its run";
    for (const fs::path& c : {c1, c2}) {
      auto again = sh("run " + kGraph + " --out A --cache '" + c.string() + "' -j 1" + kSets, d_.path);
      ASSERT_EQ(again.code, 0) << again.out;
      EXPECT_NE(again.out.find("28 nodes: 28 cached"), std::string::npos) << again.out;
      expect_outputs_of_alone("A");
    }
  }
  std::cout << "two clients without shared locks: the captures were made by both in " << computed_twice
            << " of 3 rounds (duplicate work); every run's outputs were a run alone's\n";
}

// kill -9 while the captures are being written (an attempt folder holds
// them), then the same command again: it exits 0 with a run alone's
// outputs, reuses what had finished, and the dead attempt's folder is gone.
TEST_F(NetworkCache, ARunKilledMidNodeResumesWithTheOutputsOfARunAlone) {
  const fs::path cache = mounts_->mount("mnt1") / "killed", served = mounts_->served() / "killed";
  const std::string cmd = "cd '" + d_.path.string() + "' && exec " + std::string(FURROW_BIN) + " run " + kGraph + " --out K --cache '" +
                          cache.string() + "' -j 1 -q" + kSets + " > killed.log 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), nullptr);
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  bool caught = false;
  for (int i = 0; i < 3000 && !caught; ++i) {  // up to 60 s
    caught = attempts_left(served) > 0;
    if (!caught) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (::waitpid(pid, nullptr, WNOHANG) == pid) break;
  }
  ASSERT_TRUE(caught) << "the run ended before its captures were written:\n" << read_text(d_.path / "killed.log");
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  auto again = sh("run " + kGraph + " --out K --cache '" + cache.string() + "' -j 1" + kSets, d_.path);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find(" cached "), std::string::npos) << "what finished before the kill is reused:\n" << again.out;
  expect_outputs_of_alone("K");
  EXPECT_EQ(attempts_left(served), 0u) << "the killed attempt's folder stayed";
  std::cout << "killed mid-capture on " << SshfsMounts::filesystem_of(cache) << "; the rerun's outputs were a run alone's\n";
}

// `cache clear` on the other client, then the same run on this one at once:
// this client still lists the files the other removed (sshfs keeps names
// 20 s), and opening them fails "No such file or directory". The run waits
// for its view to refresh where it takes a lock file, counts an entry that
// is gone as a miss, and exits 0 with a run alone's outputs, calling nothing
// corrupt. Before, it failed at its first node ("cannot create the lock file").
TEST_F(NetworkCache, AClearOnTheOtherClientCostsARecomputeNotAFailure) {
  const fs::path here = mounts_->mount("mnt1") / "cleared", there = mounts_->mount("mnt2") / "cleared";
  auto first = sh("run " + kGraph + " --out F --cache '" + here.string() + "' -j 1 -q" + kSets, d_.path);
  ASSERT_EQ(first.code, 0) << first.out;
  auto clear = sh("cache clear --cache '" + there.string() + "'", d_.path);
  ASSERT_EQ(clear.code, 0) << clear.out;
  EXPECT_NE(clear.out.find("cleared 84 entries"), std::string::npos) << clear.out;
  auto again = sh("run " + kGraph + " --out G --cache '" + here.string() + "' -j 1" + kSets, d_.path);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("28 nodes: 28 computed"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("corrupt"), std::string::npos) << again.out;
  expect_outputs_of_alone("G");
}
