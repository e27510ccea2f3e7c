#pragma once
// Named regions of a face where wrinkles live (forehead, glabella, crow's
// feet, under-eye, nasolabial, cheeks, chin), as soft per-vertex weights in
// [0, 1], placed from the face's 68 iBUG landmarks so that they mean the same
// on any topology and in any units: positions are measured in a frame the
// landmarks span (origin between the eye centres, x toward the subject's
// left eye, y up toward the brows) with the inter-ocular distance (IOD, eye
// centre to eye centre) as the unit. Every region's edge is a soft border
// `border` IOD wide, centred on the edge: weight 1 inside by half the band,
// 0 outside by half the band.
//
//   FaceRegions r = face_regions(positions, landmarks);
//   Eigen::VectorXd forehead = r.weights.col(r.index("forehead"));
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace furrow {

// A line in the landmark frame (IOD units).
struct CreaseLine {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();
};

struct FaceRegions {
  std::vector<std::string> names;  // region_names(), in order
  Eigen::MatrixXd weights;         // V × names.size()
  Eigen::MatrixX2d frame;          // V × 2: each vertex in the landmark frame (IOD units)
  double iod = 0;                  // the inter-ocular distance, in the positions' units
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the frame's origin, between the eye centres
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: x (to the left eye), y (up), z (out of the face)
  double border = 0;               // the soft border's width, IOD
  // The nasolabial fold's line on each side ([0]: the subject's left), from
  // beside the nostril's wing to below and outside the mouth corner: where a
  // smile folds the skin into one crease.
  CreaseLine nasolabial[2];
  int index(const std::string& name) const;  // -1 when unknown
};

// forehead, glabella, crows_feet_L, crows_feet_R, under_eye_L, under_eye_R,
// nasolabial_L, nasolabial_R, cheek_L, cheek_R, chin (L: the subject's left).
const std::vector<std::string>& region_names();

// The default soft border: 0.08 IOD (about 5 mm on an adult face).
constexpr double kRegionBorder = 0.08;

// Throws std::invalid_argument when fewer than 68 landmarks are given, one
// is out of range or -1 among those the regions use, or the eyes coincide.
FaceRegions face_regions(const Eigen::MatrixX3d& positions, const std::vector<int>& landmarks,
                         double border = kRegionBorder);

// Per-vertex gain from per-region gains: 1 + Σ (gain_r − 1)·weight_r, so a
// region's core takes its gain, the soft border blends to 1 outside, and
// where two regions' borders overlap their changes add. Throws
// std::invalid_argument naming an unknown region (and listing the names) or
// a negative gain.
Eigen::VectorXd region_gain_field(const FaceRegions& regions, const std::vector<std::pair<std::string, double>>& gains);

// Region gains from "region=gain" entries (as a graph's {forehead: 1.5}
// arrives). Throws std::invalid_argument on an entry that is not one, e.g.
// "param 'gains': 'forehead' is not region=gain (...)". Names are checked by
// region_gain_field.
std::vector<std::pair<std::string, double>> parse_region_gains(const std::vector<std::string>& entries);

// Throws std::invalid_argument naming an unknown region (and listing the
// names) or a negative gain: what a node checks at validate.
void check_region_gains(const std::vector<std::pair<std::string, double>>& gains);

// Distance (IOD) of a landmark-frame point from a segment.
double distance_to_segment(const Eigen::Vector2d& p, const CreaseLine& line);

}  // namespace furrow
