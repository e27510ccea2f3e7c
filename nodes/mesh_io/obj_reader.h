#pragma once
// Wavefront OBJ reader for face meshes: positions, per-corner texture
// coordinates (`vt` indexed independently of `v`, so UV seams and permuted
// layouts such as MediaPipe's survive), polygons fan-triangulated, negative
// (relative) indices, and checks that name the file and line of the problem.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "graph/types/tri_mesh.h"

namespace furrow {

struct MeshReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ObjReadOptions {
  // Keep only the first N vertices (0: all); polygons that use others are
  // dropped. ICT-FaceKit's face region is its first 9,409 vertices.
  size_t keep_vertices = 0;
  // Non-manifold polygons are an error (naming the line) rather than dropped.
  bool strict_manifold = false;
};

struct ObjReport {
  size_t vertices = 0, uvs = 0, polygons = 0, triangles = 0;
  size_t dropped_degenerate = 0, dropped_non_manifold = 0, dropped_outside = 0;
  bool has_uvs = false;
};

// Throws MeshReadError("path:line: ...") for unreadable files, bad numbers,
// NaN/Inf coordinates, out-of-range indices, or mixed UV/no-UV faces.
TriMesh read_obj(const std::filesystem::path& path, const ObjReadOptions& opts = {}, ObjReport* report = nullptr);

}  // namespace furrow
