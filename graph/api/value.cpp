#include "graph/api/value.h"


namespace furrow {

std::filesystem::path with_default_extension(const std::filesystem::path& path, const std::string& ext) {
  if (path.has_extension()) return path;
  auto p = path;
  p += ext;
  return p;
}

}  // namespace furrow
