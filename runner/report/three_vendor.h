#pragma once
// three.js and its classic (non-module) OrbitControls and GLTFLoader copied from Debian's
// libjs-three into a page's folder: ES modules do not load from file://,
// these do, and a page then needs nothing from outside its folder.
//
//   if (!copy_three_js(dir / "vendor", warn)) ...;   // no 3D on that page
#include <filesystem>
#include <functional>
#include <string>

namespace furrow::report {

// Copies three.min.js, OrbitControls.js and GLTFLoader.js into `vendor` (kept where the
// same size is there already); false, with `warn` saying why, when
// libjs-three is not installed.
bool copy_three_js(const std::filesystem::path& vendor, const std::function<void(const std::string&)>& warn);

}  // namespace furrow::report
