#pragma once
// One folder served over SFTP and mounted with sshfs under several names
// (scripts/local-sshfs.sh): each mount is a client of a network-like
// filesystem; flocks reach the processes of one mount, not another's. For
// the tests of a cache on such a filesystem; stopped, by the pids the
// script recorded, when it goes.
//
//   SshfsMounts fs({"mnt1", "mnt2"});
//   if (fs.not_here) GTEST_SKIP() << fs.why;
//   run("--cache " + (fs.mount("mnt1") / "cache").string());
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "test_support.h"

namespace furrow::test {

struct SshfsMounts {
  std::filesystem::path dir;  // the script's FURROW_SSHFS_DIR: export/ and the mount points
  bool up = false;            // every mount is up
  bool not_here = false;      // no sshfs, sftp-server or FUSE here (the script exits 3): a skip, not a failure
  std::string why;            // what the script said

  explicit SshfsMounts(const std::vector<std::string>& names) {
    dir = std::filesystem::temp_directory_path() / ("furrow-sshfs-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}()));
    up = true;
    for (const std::string& n : names) {
      const std::string log = dir.string() + ".log";
      const int rc = std::system((env() + " '" + script().string() + "' start " + n + " > '" + log + "' 2>&1").c_str());
      why += read_text(log);
      std::filesystem::remove(log);
      if (!WIFEXITED(rc) || WEXITSTATUS(rc) != 0) {
        up = false;
        not_here = WIFEXITED(rc) && WEXITSTATUS(rc) == 3;
        break;
      }
    }
  }
  ~SshfsMounts() {
    (void)std::system((env() + " '" + script().string() + "' stop > /dev/null 2>&1").c_str());
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  SshfsMounts(const SshfsMounts&) = delete;
  SshfsMounts& operator=(const SshfsMounts&) = delete;

  std::filesystem::path mount(const std::string& name) const { return dir / name; }
  // The served folder itself: what every client sees, without their caches.
  std::filesystem::path served() const { return dir / "export"; }
  // "fuse.sshfs furrow-sshfs:mnt1": the filesystem a path is on (findmnt), for the test's log.
  static std::string filesystem_of(const std::filesystem::path& p) {
    const std::filesystem::path out = std::filesystem::temp_directory_path() / ("findmnt-" + std::to_string(::getpid()));
    (void)std::system(("findmnt -n -o FSTYPE,SOURCE -T '" + p.string() + "' > '" + out.string() + "' 2>&1").c_str());
    std::string text = read_text(out);
    std::filesystem::remove(out);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    return text;
  }

 private:
  static std::filesystem::path script() { return std::filesystem::path(FURROW_SOURCE_DIR) / "scripts" / "local-sshfs.sh"; }
  std::string env() const { return "FURROW_SSHFS_DIR='" + dir.string() + "'"; }
};

}  // namespace furrow::test
