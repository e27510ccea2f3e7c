#include "base/io/file_extension.h"

#include <algorithm>
#include <cctype>

namespace furrow {

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

}  // namespace furrow
