#pragma once
// Moves a finished folder to its final name in one rename, so a reader sees
// all of it or none. Where the final name is taken, by another process that
// computed the same thing at once (a filesystem without locks across
// clients) or by an earlier attempt that crashed before using it:
// - the same files, byte for byte: that folder stays (a reader of it is not
//   disturbed) and the finished one is removed;
// - different (damaged since): it is replaced.
//
//   publish_folder(attempt.path() / "captures", work / "captures");
#include <filesystem>

namespace furrow {

enum class Published { Moved, KeptTheSame, Replaced };

Published publish_folder(const std::filesystem::path& finished, const std::filesystem::path& final_name);

// Whether two folders hold the same regular files (names, sizes, bytes) and
// subfolders.
bool same_folder_content(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace furrow
