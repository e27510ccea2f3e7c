#pragma once
// Non-rigid registration of a source mesh onto a target surface of any
// topology (the paper's section 6.1: S_n onto T_n and onto each T_e), by
// optimal-step non-rigid ICP (Amberg, Romdhani & Vetter 2007): an affine
// transform per source vertex, kept similar across edges by a stiffness
// term that is relaxed stage by stage, pulled to the closest target points
// (found with a k-d tree, on the target's triangles) and to the marker
// correspondences. Closest points whose normals disagree, that lie on the
// target's border, or that are too far are rejected.
//
// Units are normalised first: a similarity from the markers brings the
// source into the target's frame and scale, and the solve runs on
// coordinates divided by the target's size, so weights mean the same for
// faces in cm, mm or metres.
//
//   NonRigidIcpOptions o;
//   Registration r = register_nonrigid(Fs, Vs, Ft, Vt, markers, o);
//   r.positions;            // the source's topology on the target's surface
//   r.report.marker_rms;    // target units
//
// Plain Eigen (nanoflann for the k-d tree); no engine dependency.
#include <Eigen/Dense>
#include <functional>
#include <utility>
#include <vector>

#include "base/geometry/surface_locator.h"

namespace furrow {

struct NonRigidIcpOptions {
  // Stiffness per stage, relaxed from rigid-like to flexible (Amberg's α).
  std::vector<double> stiffness = {100, 50, 20, 10, 5, 2, 1, 0.5};
  int iterations_per_stage = 3;    // closest points re-found this often per stage
  double marker_weight = 10;       // β: markers as heavily weighted constraints
  double max_normal_angle = 60;    // degrees; larger disagreement rejects a match
  double max_distance = 0.1;       // fraction of the target's size beyond which a match is rejected
  // A match on the target's border is accepted when the vertex is at most
  // this many of the target's mean edge lengths from it: a source whose
  // border meets the target's lands on it, one reaching further floats.
  double border_tolerance = 0.5;
  double translation_weight = 1;   // γ: the translation part's weight in the stiffness term
  // The linear solver: CHOLMOD's supernodal Cholesky (default), or Eigen's
  // simplicial LDLᵀ (make bench compares them).
  bool supernodal = true;
  // Called after every iteration with (stage, iteration, surface RMS in target units).
  std::function<void(int, int, double)> progress;
};

// Distances in target units. The surface figures cover every source vertex,
// rejected ones too: a source that reaches past the target's border has
// vertices floating off the target, and a registration that hides them
// misleads whatever uses its result.
struct RegistrationReport {
  double marker_rms = 0;         // registered source markers to target markers
  double surface_rms = 0;        // every source vertex to its closest target point
  double surface_max = 0;        // the largest of those distances
  double accepted_rms = 0;       // the same over accepted vertices only (what NICP fits)
  double rejected_fraction = 0;  // share of source vertices with no accepted match at the end
  double beyond_border_fraction = 0;  // of which: beyond the target's border
  double scale = 1;              // of the initial similarity (target units per source unit)
  double marker_misfit = 0;      // the markers' RMS distance after it, over their spread (marker_frame.h)
  int worst_marker = -1;         // the marker farthest off after it
  int iterations = 0;
};

// Above the first markers misfit (RegistrationReport::marker_misfit) a
// registration warns, above the second it is refused: measured 0.03-0.12 for
// the same points on two people (procedural faces, MediaPipe's 18, ICT's 68,
// found ones), 0.93 for a landmark list in reverse order.
constexpr double kMarkerMisfitWarning = 0.25;
constexpr double kMarkerMisfitLimit = 0.5;

// Above this rejected fraction a registration deserves a warning: the
// source covers much more than the target (or the markers are off).
constexpr double kLargeRejectedFraction = 0.1;

struct Registration {
  Eigen::MatrixX3d positions;  // source vertices, registered (target units)
  RegistrationReport report;
};

// `markers`: (source vertex, target vertex) pairs, at least 4 not all in a
// plane. Throws std::invalid_argument naming a marker out of range, a
// triangle naming a missing vertex, too few markers, or markers that are not
// the same points on both (a misfit above kMarkerMisfitLimit).
Registration register_nonrigid(const Eigen::MatrixX3i& source_F, const Eigen::MatrixX3d& source_V, const Eigen::MatrixX3i& target_F,
                               const Eigen::MatrixX3d& target_V, const std::vector<std::pair<int, int>>& markers,
                               const NonRigidIcpOptions& options = {});

}  // namespace furrow
