#include "graph/store/group_cache.h"

#include <cerrno>
#include <cstring>
#include <fmt/format.h>
#include <grp.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace furrow {

namespace {
gid_t group_id(const std::string& group) {
  if (const struct group* g = ::getgrnam(group.c_str())) return g->gr_gid;
  throw std::runtime_error(fmt::format("there is no Unix group '{}' here (`getent group` lists them)", group));
}

void share(const fs::path& p, gid_t gid, bool folder) {
  if (::lchown(p.c_str(), uid_t(-1), gid) != 0)
    throw std::runtime_error(
        fmt::format("{}: cannot give it to the group: {} (its owner, or root, runs the same `furrow cache "
                    "init --group` again)",
                    p.string(), std::strerror(errno)));
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0 || S_ISLNK(st.st_mode)) return;
  const mode_t mode = folder ? (st.st_mode & 07777) | S_ISGID | S_IRWXG : (st.st_mode & 07777) | S_IRGRP | S_IWGRP;
  if (::chmod(p.c_str(), mode) != 0)
    throw std::runtime_error(fmt::format("{}: cannot make it group-writable: {}", p.string(), std::strerror(errno)));
}
}  // namespace

void make_group_cache(const fs::path& root, const std::string& group) {
  const gid_t gid = group_id(group);
  fs::create_directories(root);
  for (const char* sub : {"objects", "tmp", "recipes", "work", "leases", "locks"}) fs::create_directories(root / sub);
  share(root, gid, true);
  for (const auto& e : fs::recursive_directory_iterator(root)) share(e.path(), gid, e.is_directory() && !e.is_symlink());
}

bool is_group_cache(const fs::path& root) {
  struct stat st {};
  return ::stat(root.c_str(), &st) == 0 && (st.st_mode & S_ISGID);
}

void share_files_with_group(const fs::path& root) {
  if (!is_group_cache(root)) return;
  const mode_t old = ::umask(0);
  ::umask(old & ~mode_t(S_IWGRP | S_IRGRP));
}

}  // namespace furrow
