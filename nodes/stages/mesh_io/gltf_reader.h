#pragma once
// A glTF 2.0 scene (.glb or .gltf) as Furrow reads a face: every triangle
// primitive of the default scene placed by its node's transform (so
// KHR_mesh_quantization's dequantizing transforms apply), welded where
// vertices share a position and motion (glTF splits vertices at UV seams;
// the face must stay one surface), with the morph targets by name
// (mesh.extras.targetNames) and the animation clips' morph weights over time.
// EXT_meshopt_compression is decoded (meshopt_gltf.h); quantized and sparse
// accessors are read; skins are ignored (the bind pose is read) with a warning.
//
//   GltfScene s = read_gltf("facecap.glb");
//   TriMesh m = build_tri_mesh(s.soup, {}, "facecap.glb", s.where, &report);
//   s.morph_names[k]; s.morph_deltas[k][position];   // per soup position
//   s.clips[0].weights(frame, k);                     // clip's names, at clip.times
//
// Plain C++ on tinygltf; no engine dependency.
#include <Eigen/Dense>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "nodes/stages/mesh_io/polygon_soup.h"

namespace furrow {

struct GltfClip {
  std::string name;
  std::vector<std::string> names;  // the morph targets it moves (the file's spelling)
  std::vector<double> times;       // seconds, increasing: every keyframe time of its weight channels
  Eigen::MatrixXd weights;         // times × names, interpolated as the clip says (LINEAR, STEP, CUBICSPLINE's values)
};

struct GltfScene {
  PolygonSoup soup;                                       // positions welded; uvs per corner (TEXCOORD_0)
  std::vector<std::string> morph_names;                   // union over meshes, by name
  std::vector<std::vector<TriMesh::Point>> morph_deltas;  // [target][soup position], world space; 0 where a mesh lacks it
  std::vector<GltfClip> clips;
  std::vector<std::string> warnings;                      // skins, lines and points skipped, node motion in clips
  size_t meshes = 0, primitives = 0, welded = 0;          // welded: glTF vertices merged into another
  // "FILE: meshes[m].primitives[p]" for polygon i (soup.polygon_lines[i] holds i).
  std::function<std::string(size_t)> where;
};

// Throws MeshReadError naming the file (and the accessor, buffer view or
// primitive): not glTF, a broken accessor, no triangles in the scene.
GltfScene read_gltf(const std::filesystem::path& file);

// Only the clips (no welding of the geometry): for a performance file.
std::vector<GltfClip> read_gltf_clips(const std::filesystem::path& file, std::vector<std::string>& warnings);

}  // namespace furrow
