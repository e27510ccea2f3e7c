#pragma once
// A client of a network filesystem (sshfs, NFS) may go on listing, for a
// while, a file or folder that another client removed (a `furrow cache
// clear` on another machine): making or opening something under it then
// fails "No such file or directory" though its parent looks present. Where
// that is what ENOENT means, these wait for the view to refresh, for as
// long as a client keeps one (sshfs: 20 s; NFS: acdirmax, 60 s), instead
// of failing the run.
//
//   make_folders(cache / "work" / key / "attempts");   // create_directories, through a stale view
//   for (StaleView view; fd < 0 && errno == ENOENT && view.wait();) fd = ::open(...);
#include <chrono>
#include <filesystem>

namespace furrow {

// How long a view may stay stale before the failure is real.
constexpr std::chrono::seconds kStaleViewFor{90};

// std::filesystem::create_directories, retried while it fails with ENOENT.
void make_folders(const std::filesystem::path& folder);

class StaleView {
 public:
  // Sleeps half a second and says whether to try again (false once
  // kStaleViewFor has passed since the first call).
  bool wait();

 private:
  std::chrono::steady_clock::time_point since_{};
  bool started_ = false;
};

}  // namespace furrow
