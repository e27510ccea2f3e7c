#include "runner/report/three_vendor.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "base/io/atomic_file.h"

namespace fs = std::filesystem;

namespace furrow::report {

namespace {
const fs::path kThreeDir = "/usr/share/javascript/three";  // Debian's libjs-three
}

bool copy_three_js(const fs::path& vendor, const std::function<void(const std::string&)>& warn) {
  const std::pair<const char*, fs::path> files[] = {{"three.min.js", kThreeDir / "three.min.js"},
                                                    {"OrbitControls.js", kThreeDir / "examples/js/controls/OrbitControls.js"},
                                                    {"GLTFLoader.js", kThreeDir / "examples/js/loaders/GLTFLoader.js"}};
  for (auto& [name, from] : files) {
    std::error_code ec;
    if (!fs::exists(from, ec)) {
      if (warn) warn(fmt::format("{} is missing (Debian package libjs-three): the page has no 3D view", from.string()));
      return false;
    }
    fs::create_directories(vendor);
    const fs::path to = vendor / name;
    if (!fs::exists(to, ec) || fs::file_size(to, ec) != fs::file_size(from, ec)) {
      std::ifstream in(from, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      write_file_atomic(to, text.str());
    }
  }
  return true;
}

}  // namespace furrow::report
