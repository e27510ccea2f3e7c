#pragma once
// Wavefront OBJ writer: positions with shortest round-trip numbers, one `vt`
// per face corner (so UV seams survive), triangles as `f v/vt`.
#include <filesystem>
#include <string>

#include "base/geometry/tri_mesh.h"

namespace furrow {

std::string obj_text(const TriMesh& mesh);
// Writes through a temporary file and a rename, so readers never see half a file.
void write_obj(const std::filesystem::path& path, const TriMesh& mesh);

}  // namespace furrow
