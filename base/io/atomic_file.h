#pragma once
// Whole-file writes that a reader (or a crash) never sees half done: the
// bytes go to a temporary file first, then rename(2) puts it in place, so the
// path holds the old file, none, or the whole new one; the file is synced
// before the rename and its folder after, so a power cut cannot leave a
// renamed but empty file either. A file that holds exactly these bytes
// already is left as it is (no write, no sync, its time kept): reruns write
// the same exports and pages again, and a kept time tells what derives from
// the file (the run page's thumbnails) that it has not changed.
//
//   write_file_atomic("out/metrics.json", text);
//   write_file_atomic(cache / "ab12", bytes, cache / "tmp");  // temporary elsewhere
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace furrow {

// A failed write: the message names the path and the system's reason;
// `error` is errno's value (ENOSPC: the filesystem is full), for callers
// that know what the file is and what the user can do about it.
struct WriteError : std::runtime_error {
  WriteError(const std::string& what, int error) : std::runtime_error(what), error(error) {}
  int error;
};

// Creates the parent folder when missing. The temporary goes into `tmp_dir`
// (default: beside `path`; it must be on the same filesystem) and is unique per
// process and call, so concurrent writers never share one. Throws
// WriteError naming the path when the write fails (disk full); the
// temporary is gone by then.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes,
                       const std::filesystem::path& tmp_dir = {});

// The same without the two syncs, for files whose damage is detected and
// repaired (checksummed cache entries) and that a later sync_filesystem()
// makes durable in one go: a sync per file costs more than the rest of the
// write (0.05-1.8 ms against ~10 us; the most of a foreach frame's cost).
void write_file_atomic_unsynced(const std::filesystem::path& path, std::string_view bytes,
                                const std::filesystem::path& tmp_dir = {});

// Everything written to the filesystem holding `path` so far reaches the
// disk (syncfs(2)). Throws naming the path when it cannot.
void sync_filesystem(const std::filesystem::path& path);

}  // namespace furrow
