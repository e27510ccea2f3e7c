#pragma once
// A cache several users of one Unix group write to (`furrow cache init
// --group G`): every folder belongs to the group, group-writable, with the
// setgid bit, so what anyone makes inside stays the group's; and a process
// that opens such a cache makes its files group-writable (umask without
// the group's write bit), so another member can resume a node's work
// folder, take a lock file or remove an entry in gc.
//
//   make_group_cache("/shared/furrow-cache", "vision");   // once, by a member
//   DiskCache cache("/shared/furrow-cache");              // any member, any time
//
// POSIX only; no engine dependency.
#include <filesystem>
#include <string>

namespace furrow {

// Makes `root` (and its folders) a cache of `group`, and converts what is
// already there: folders 2775, files group-writable, all of the group.
// Throws naming the group or the path that cannot be changed and why.
void make_group_cache(const std::filesystem::path& root, const std::string& group);

// Whether `root` is a group cache (its folder has the setgid bit).
bool is_group_cache(const std::filesystem::path& root);

// In a group cache, this process's files from now on are group-writable.
void share_files_with_group(const std::filesystem::path& root);

}  // namespace furrow
