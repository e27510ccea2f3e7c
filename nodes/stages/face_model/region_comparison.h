#pragma once
// Transferred wrinkles against a face's own true ones, region by region (the
// paper's Fig. 17 as a measurement): per face region (face_regions.h), how
// much of the true depth the result keeps and the RMS of the difference,
// each vertex weighted by its region weight; and whether the result puts
// wrinkles where the truth has none: the result's RMS outside the regions
// that hold the truth's wrinkles over its RMS inside them (a low-frequency
// offset over the whole face shows as a large ratio).
//
//   RegionComparison c = compare_by_region(result, truth, face_regions(V, landmarks));
//   c.kept[c.index("forehead")];  c.outside_ratio;
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/geometry/surface_low_pass.h"
#include "nodes/stages/face_model/face_regions.h"

namespace furrow {

struct RegionComparison {
  std::vector<std::string> regions;
  Eigen::VectorXd kept, rms, truth_rms, result_rms;  // per region (weighted by the region's weights)
  // The weighted sums they come from, per region, so that several frames
  // add up to one fit: Σ w·e·t, Σ w·t², Σ w·(e − t)², Σ w.
  Eigen::VectorXd sum_et, sum_tt, sum_error_sq, sum_weight;
  std::vector<bool> wrinkled;                        // the truth's RMS there is at least `wrinkled_fraction` of the largest region's
  double inside_rms = 0, outside_rms = 0;            // the result's, where a wrinkled region's weight is > 0.5 / where every one's is 0
  double outside_ratio = 0;                          // outside_rms / inside_rms (0 when nothing is inside)
  double truth_outside_ratio = 0;                    // the same of the truth: what the result's is to be read against
  int index(const std::string& name) const;          // -1 when unknown
};

// result and truth: one value per vertex of the regions' mesh. Throws
// std::invalid_argument for sizes that disagree.
RegionComparison compare_by_region(const Eigen::VectorXd& result, const Eigen::VectorXd& truth, const FaceRegions& regions,
                                   double wrinkled_fraction = 0.25);

// Where a field holds wrinkles, vertex by vertex rather than by named
// region (a squint's lines run past the crow's-feet region into the temples
// and down the nose): the field's local mean square (its square through
// `local`, a low-pass of a few millimetres) at least fraction² of the
// largest, so a vertex between two furrows counts as inside.
std::vector<bool> wrinkled_vertices(const SurfaceLowPass& local, const Eigen::VectorXd& field, double fraction);

// RMS of `values` where `inside` is false over its RMS where it is true (0
// when nothing inside is nonzero). Throws std::invalid_argument for sizes
// that disagree.
double outside_over_inside(const Eigen::VectorXd& values, const std::vector<bool>& inside);

}  // namespace furrow
