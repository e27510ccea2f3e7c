#pragma once
// A mesh as the run page's 3D viewer takes it: float positions, triangle
// indices and, where the mesh has them, its per-vertex wrinkle displacement
// (property 'wrinkle' or 'displacement': colour) and its coarse positions
// (vector property 'coarse': the wrinkles on/off toggle). Written as a
// script, report/meshes/ID.js, that hands the arrays to the page.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow {
struct Mesh;
}

namespace furrow::report {

struct MeshPreview {
  std::vector<float> positions;   // x, y, z per vertex
  std::vector<uint32_t> indices;  // three per triangle
  std::vector<float> wrinkle;     // per vertex; empty when the mesh has none
  std::string wrinkle_name;
  std::vector<float> coarse;      // x, y, z per vertex; empty when the mesh has none
  size_t vertices() const { return positions.size() / 3; }
  size_t faces() const { return indices.size() / 3; }
};

MeshPreview preview_of(const Mesh& mesh);
// From an exported file: OBJ gives the shape; a PLY also its properties.
MeshPreview preview_of_file(const std::filesystem::path& file);

// report/meshes/ID.js: `furrowMesh("ID", {...})`, the arrays base64-coded
// little-endian float32/uint32 (what the viewer's typed arrays read).
void write_preview_script(const MeshPreview& preview, const std::string& id, const std::filesystem::path& file);

}  // namespace furrow::report
