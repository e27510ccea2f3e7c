#pragma once
// A file's extension in lower case (".obj", ".glb"; "" for none): how the
// readers that choose a format by name compare it (FACE.GLB is a .glb).
#include <filesystem>
#include <string>

namespace furrow {

std::string lower_extension(const std::filesystem::path& file);

}  // namespace furrow
