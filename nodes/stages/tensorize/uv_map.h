#pragma once
// Tensorization (paper section 4): per-vertex values (displacement along the
// normal) ↔ an H×W map over the mesh's UV layout. The forward direction
// rasterizes every UV triangle with its own corner UVs, so UV seams are
// handled per side, and interpolates barycentrically across the gaps
// between vertices; the inverse samples the map bilinearly at each corner's
// UV and averages a vertex's corners. Texels just outside the UV islands are
// filled from their covered neighbours (so sampling at an island's edge
// stays exact) but are not in the validity mask.
// Row 0 of a map is v = 1 (top), texel (r, c) is centred at
// u = (c + 0.5)/W, v = 1 − (r + 0.5)/H. Plain Eigen/OpenMesh.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

// Which triangle covers each texel, with barycentric weights: computed once
// per topology and resolution, reused for every frame.
struct UvRaster {
  int height = 0, width = 0;
  std::vector<int> triangle;       // H·W, −1 where no triangle covers the texel
  std::vector<int> corner_vertex;  // 3 per triangle: vertex indices
  std::vector<float> weights;      // 3 per texel (barycentric)
  std::vector<uint8_t> mask;       // H·W, 1 = covered
  int padding = 2;                 // rings of texels filled outside the islands
  size_t covered() const;
};

// Throws std::invalid_argument if the mesh has no UVs or the size is out of 1..8192.
UvRaster rasterize_uv(const TriMesh& mesh, int height, int width, int padding = 2);

// H×W row-major values (float), with the padding ring filled; zero elsewhere.
std::vector<float> values_to_map(const UvRaster& raster, const Eigen::VectorXd& vertex_values);

// Fills `rings` rings of texels around the `filled` ones (H·W, nonzero =
// filled), each with the mean of its already-filled 8-neighbours.
void pad_map(std::vector<float>& map, std::vector<uint8_t> filled, int height, int width, int rings);

// The four texels (row-major indices, clamped to the map) and weights that
// bilinear sampling at (u, v) reads: sample_map's stencil.
struct BilinearStencil {
  int texel[4];
  double weight[4];
};
BilinearStencil bilinear_stencil(double u, double v, int height, int width);

// Bilinear samples at every corner's UV, averaged per vertex (a seam vertex
// has several corners). `map` is H×W row-major.
Eigen::VectorXd sample_map(const TriMesh& mesh, const std::vector<float>& map, int height, int width);
// sample_map as a matrix: vertices × H·W texels (sample_map(map) = S · map).
Eigen::SparseMatrix<double, Eigen::RowMajor> sampling_operator(const TriMesh& mesh, int height, int width);

}  // namespace furrow
