#include "base/io/publish_folder.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>

#include "base/io/attempt_folder.h"

namespace furrow {
namespace fs = std::filesystem;

namespace {
// Relative path -> size (-1 for a folder) of everything under `root`.
std::map<fs::path, std::intmax_t> listing(const fs::path& root) {
  std::map<fs::path, std::intmax_t> out;
  for (auto& e : fs::recursive_directory_iterator(root)) {
    const fs::path rel = e.path().lexically_relative(root);  // no stat per name, as fs::relative makes
    if (e.is_directory()) out[rel] = -1;
    else
      out[rel] = e.is_regular_file() ? std::intmax_t(e.file_size()) : -2;  // anything else never matches a file
  }
  return out;
}

bool same_bytes(const fs::path& a, const fs::path& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  if (!fa || !fb) return false;
  constexpr size_t kChunk = 1 << 16;
  std::string ba(kChunk, '\0'), bb(kChunk, '\0');
  while (fa && fb) {
    fa.read(ba.data(), kChunk), fb.read(bb.data(), kChunk);
    if (fa.gcount() != fb.gcount() || !std::equal(ba.begin(), ba.begin() + fa.gcount(), bb.begin())) return false;
  }
  return fa.eof() && fb.eof();
}
}  // namespace

bool same_folder_content(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (!fs::is_directory(a, ec) || !fs::is_directory(b, ec)) return false;
  const auto la = listing(a), lb = listing(b);
  if (la != lb) return false;
  for (auto& [rel, size] : la)
    if (size >= 0 && !same_bytes(a / rel, b / rel)) return false;
  return true;
}

Published publish_folder(const fs::path& finished, const fs::path& final_name) {
  std::error_code ec;
  fs::rename(finished, final_name, ec);  // an empty folder under the name is replaced too
  if (!ec) return Published::Moved;
  if (!fs::exists(final_name)) throw fs::filesystem_error("cannot publish", finished, final_name, ec);
  if (same_folder_content(finished, final_name)) {
    fs::remove_all(finished);
    return Published::KeptTheSame;
  }
  // Damaged since it was published: moved aside in one rename, then replaced.
  const fs::path aside = final_name.parent_path() / (final_name.filename().string() + ".replaced." + unique_attempt_name());
  fs::rename(final_name, aside);
  fs::rename(finished, final_name);
  fs::remove_all(aside, ec);
  return Published::Replaced;
}

}  // namespace furrow
