#pragma once
// The fitted tensorization: the map whose bilinear samples at the vertices
// (sample_map, the inverse used everywhere downstream) reproduce the vertex
// values best, in the least-squares sense.
//
// Why: rasterizing (values_to_map) point-samples the piecewise-linear field
// at texel centres and sample_map then interpolates those bilinearly, two
// low-pass steps in a row. Where a texel is wider than a furrow's crest the
// round trip halves the furrow (measured on the procedural wrinkles: 42% of
// the depth kept at 64², 68% at 128²). Fitting the texels to the samples
// instead keeps what the resolution can hold: most of the furrow at 128².
//
//   minimise  Σ_v (A x − d)_v²  +  μ · Σ_t (x_t − r_t)²
//
// A is sample_map's operator (rows: vertices, a vertex's corners averaged),
// r the rasterized map. The prior decides only what the samples leave open
// (texels between vertices at high resolution, where the fit then equals the
// rasterized map; see `prior_weight`). The normal matrix depends on the
// topology and the size alone, so it is factored once and every frame costs
// one back-substitution. Plain Eigen/OpenMesh.
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "base/geometry/tri_mesh.h"
#include "nodes/stages/tensorize/uv_map.h"

namespace furrow {

class UvFit {
 public:
  // μ relative to a texel that one vertex samples with full weight. Small:
  // the samples rule wherever they speak; large: the rasterized map.
  static constexpr double kDefaultPriorWeight = 1e-3;

  // Throws std::invalid_argument as rasterize_uv does.
  UvFit(const TriMesh& mesh, int size, double prior_weight = kDefaultPriorWeight);
  ~UvFit();
  UvFit(const UvFit&) = delete;
  UvFit& operator=(const UvFit&) = delete;

  const UvRaster& raster() const { return raster_; }
  int size() const { return raster_.height; }

  // size × size row-major map: the fitted texels, the padding ring refilled
  // from them (as values_to_map does), zero elsewhere.
  std::vector<float> encode(const Eigen::VectorXd& vertex_values) const;

 private:
  struct Solver;  // A, the factored normal matrix and which texels are unknowns
  UvRaster raster_;
  double prior_weight_;
  std::unique_ptr<Solver> solver_;
};

}  // namespace furrow
