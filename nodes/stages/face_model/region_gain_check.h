#pragma once
// How exactly a per-region gain did what it says, measured on per-vertex
// values before and after (wrinkle displacement on the reference, or what
// reached a target of another topology after transfer): inside each gained
// region's core (its weight 1, no other gained region's border there) the
// RMS must scale by the gain; outside every gained region and its border
// band (all their weights 0) nothing may change.
//
//   RegionGainCheck c = check_region_gain(regions, {{"forehead", 2}}, before, after);
//   c.gain_error;  // e.g. 0.004: the forehead's RMS scaled by 2 within 0.4%
//   c.leakage;     // e.g. 0.001: the largest change outside, over the cores' RMS
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "nodes/stages/face_model/face_regions.h"

namespace furrow {

struct RegionScaling {
  std::string region;
  double gain = 1;           // asked
  double ratio = 0;          // RMS after over RMS before, in the region's core
  double error = 0;          // |ratio / gain − 1|; for gain 0, the ratio itself
  int core_vertices = 0;
};

struct RegionGainCheck {
  std::vector<RegionScaling> regions;  // one per gain other than 1
  double gain_error = 0;     // the largest of the regions' errors
  double leakage = 0;        // RMS of (after − before) outside every gained region and its band, over the cores' RMS before
  int outside_vertices = 0;
};

// `gains` as region_gain_field takes them; gains of exactly 1 are no change
// and are skipped. Throws std::invalid_argument when the sizes differ, a
// region is unknown, a gained region has no core vertex, nothing lies
// outside, or the values are zero in every core (nothing to scale).
RegionGainCheck check_region_gain(const FaceRegions& regions, const std::vector<std::pair<std::string, double>>& gains,
                                  const Eigen::VectorXd& before, const Eigen::VectorXd& after);

}  // namespace furrow
