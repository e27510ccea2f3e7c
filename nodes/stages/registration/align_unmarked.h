#pragma once
// A similarity that lays one face onto another with no markers at all: the
// first step of finding a new mesh's landmarks. Faces come in any pose, unit
// and extent (a face region, a whole head with neck and scalp), so the search
// starts from every way of matching the two shapes' principal axes (the 24
// rotations of a box onto a box), at the change of units their spreads
// suggest (the target taken as a face, and as a whole head), each placed where the source's front meets the target's
// surface in its facing direction (over the whole target, and over its top
// along the source's up: a bust's chest sticks out further than its nose),
// and runs trimmed rigid ICP from each; the
// best few go on with the scale free within a person's range, and the
// winner is refined on the `focus` region; the same search is run again
// with the focus region's samples alone (a bust's shoulders otherwise take
// the reference's ears and neck), and of the two refined winners the one
// whose whole source fits better is kept. A start is judged by its fit: the
// share of source points on the target, each counted 1 - (d / r)^2 for a
// distance d under r, in the source's own units (a face shrunk onto any
// patch of a head fits that patch closely in the target's units, but not
// its nose in the source's).
//
//   UnmarkedAlignment a = align_unmarked(ref_F, ref_V, F, V);
//   Eigen::Vector3d p = a.transform.apply(ref_V.row(i).transpose());  // on the face
//   a.fit;   // 0.9 for a procedural face on another, 0.6-0.7 on a real one
//
// Measured (tests/test_landmarks_found.cpp): a procedural face in any pose,
// in mm, or closed into a head is found exactly; on MediaPipe's and ICT's
// real faces the procedural reference ends 8-10 degrees off in pitch (their
// foreheads and chins are shaped otherwise), which leaves found landmarks
// about 1 cm off: rough, to be checked. ICT's mean face as the reference
// finds MediaPipe's landmarks 0.11 cm off on average, on MediaPipe made a
// bust 0.14 (3.5 before the top starts and the inner search), on ICT people
// it never saw as faces, heads and busts 0.02-0.06. A face in another
// expression (its jaw open) is fitted by bending the reference afterwards
// (articulate_reference.h), each bend's alignment refined from the found one
// (refine_unmarked below).
//
// Plain Eigen (the surface locator's nanoflann); no engine dependency.
#include <Eigen/Dense>
#include <vector>

#include "base/geometry/similarity.h"
#include "base/geometry/surface_locator.h"

namespace furrow {

struct UnmarkedAlignmentOptions {
  int samples = 600;              // source vertices used (evenly strided)
  int coarse_iterations = 10;     // rigid ICP steps from each of the 24 (or 48) starts
  int fine_iterations = 40;       // further steps for the best few
  int finalists = 4;
  double max_normal_angle = 60;   // degrees; a match whose normal disagrees more is not one
  double fit_distance = 0.03;     // r: a fraction of the source's bounding-box diagonal
  // The fine steps' scale stays within this factor of the change of units
  // the two shapes' spreads suggest (people differ by a fifth or so).
  double scale_range = 1.3;
  // Source vertices whose surroundings drive the fit (a face's inner
  // landmarks: brows, eyes, nose, mouth), or empty for all: samples are
  // taken within `focus_reach` times their farthest from their centroid,
  // where faces agree (a forehead's slope, a jaw's width, a neck differ).
  std::vector<int> focus;
  double focus_reach = 1.15;
  // The source's up (every bundled reference face is y-up): each start is
  // also placed on the top of the target along it, within 1.2 times the
  // source's height, so that a bust's or a body's face is found where a
  // chest sticks out further than the nose. Zero: no such starts.
  Eigen::Vector3d source_up = Eigen::Vector3d::UnitY();
};

struct UnmarkedAlignment {
  Similarity transform;           // source -> target
  double fit = 0;                 // 0 (nothing on the target) to 1 (every sample on it)
  double inner_fit = 0;           // the same over the focus region (the inner face); `fit` without one
  double fit_rms = 0;             // the distance of the samples within r, source units
  double runner_up_fit = 0;       // the best start that ended elsewhere (more than a tenth of the source apart)
  int starts = 0;
};

// Throws std::invalid_argument for a mesh without triangles.
UnmarkedAlignment align_unmarked(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V, const Eigen::MatrixX3i& target_F,
                                 const Eigen::MatrixX3d& target_V, const UnmarkedAlignmentOptions& options = {});

// The alignment refined from `start` (a found one, for a source bent
// another way, say its jaw opened): fine ICP on the focus region with the
// scale within `scale_range` of start's, scored as align_unmarked scores
// (`fit` 0 and `inner_fit` -1 where the ICP lost the target). The target
// comes as its locator, built once for many refinements.
UnmarkedAlignment refine_unmarked(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V, const SurfaceLocator& target,
                                  const Similarity& start, const UnmarkedAlignmentOptions& options = {});

}  // namespace furrow
