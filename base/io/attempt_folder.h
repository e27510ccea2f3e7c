#pragma once
// A folder only one attempt writes, for files a node makes and then
// publishes (publish_folder) or drops. Machines sharing a cache on a
// filesystem without locks across clients (sshfs, NFS without its lock
// manager) may compute one key at once; each attempt in its own folder,
// they never write the same file, and the cost is duplicate work.
//
//   AttemptFolder attempt(ctx.work_dir() / "attempts", AttemptFolder::OnExit::Remove);
//   write_captures(attempt.path() / "captures");
//   publish_folder(attempt.path() / "captures", ctx.work_dir() / "captures");
//
// The name is HOST-PID-N. Siblings that a process of this host left and
// that no longer runs (killed, crashed) are removed when a new one is made:
// a resumed run does not keep its predecessor's half-written files.
#include <filesystem>
#include <string>

namespace furrow {

// "node7-4242-3": this host, this process, a count. No two calls return the
// same, in any process on any machine sharing a folder (given host names
// differ).
std::string unique_attempt_name();

class AttemptFolder {
 public:
  enum class OnExit { Remove, Keep };  // Keep: the last attempt's logs stay for the user
  AttemptFolder(const std::filesystem::path& parent, OnExit on_exit);
  ~AttemptFolder();
  AttemptFolder(const AttemptFolder&) = delete;
  AttemptFolder& operator=(const AttemptFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  OnExit on_exit_;
};

// Removes PARENT's HOST-PID-N folders of this host whose process is gone;
// returns how many.
size_t remove_dead_attempts(const std::filesystem::path& parent);

}  // namespace furrow
