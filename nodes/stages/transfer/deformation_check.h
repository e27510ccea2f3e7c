#pragma once
// Is a deformed face still the face? A check for what a transfer produced
// against the mesh it started from (Eq. 11's S_e against S_n, a wrinkled
// T'_{e+w} against T'_e): triangles that flipped, how the bounding box
// changed, how far vertices moved, measured relative to the face's size so
// that it holds in any unit. A whole head given a face's expression, a
// target in other units or inverted winding all show here as motion and
// flips no expression makes.
//
//   DeformationCheck c = check_deformation(F, S_n, S_e);
//   DeformationVerdict v = judge(c, limits, reference_motion);
//   if (v.fails) throw std::runtime_error(v.message);   // names what is wrong
//   else if (!v.message.empty()) log.warn(v.message);
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>

#include "base/geometry/face_size.h"

namespace furrow {

struct DeformationCheck {
  double flipped = 0;         // fraction of triangles whose normal turned more than 90°
  Eigen::Vector3d extent_before = Eigen::Vector3d::Zero(), extent_after = Eigen::Vector3d::Zero();  // bounding boxes
  double size = 0;            // what motion is measured against (see check_deformation)
  double max_motion = 0;      // largest vertex motion / size
  double rms_motion = 0;      // RMS vertex motion / size: what moves that should not (a skull under a jaw)
  double moved_far = 0;       // fraction of vertices moving more than a tenth of the size
};

// `before` and `after` on triangles F; throws std::invalid_argument when the
// sizes disagree. `size` is the face's size in the mesh's units; 0: the
// bounding-box diagonal. A head's bounding box is not its face's: pass
// face_size() of its landmarks (base/geometry/face_size.h), so that motion compares across meshes and units.
DeformationCheck check_deformation(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& before, const Eigen::MatrixX3d& after,
                                   double size = 0);

// Where a deformation stops being plausible. Each limit has a warning level
// and a failing one; motion is judged against the driving shape's own (the
// target's T_n -> T_e, relative to its size), so a wide-open jaw is fine
// where the target opens its jaw: its largest motion, and its RMS motion,
// which shows what moves that should not.
struct DeformationLimits {
  // Measured, as ratios to these allowances: real expressions of procedural
  // faces and MediaPipe reach at most 0.85 (largest motion) and 0.88 (RMS)
  // with no flip; a procedural face closed into a whole head, given a wide
  // jaw, 2.8 and 1.54 with 3 % of its triangles flipped (its neck torn).
  double flipped_warn = 0.005, flipped_fail = 0.02;  // fractions of triangles
  double extent_warn = 1.25, extent_fail = 1.6;      // a box side may grow or shrink by this factor
  double motion_warn = 1.5, motion_fail = 2.5;       // largest motion, × (the driving's + motion_slack)
  double motion_slack = 0.1;                         // of the size: small expressions
  double rms_warn = 1.2, rms_fail = 1.5;             // RMS motion, × (the driving's + rms_slack)
  double rms_slack = 0.02;
};

struct DeformationVerdict {
  bool fails = false;
  std::string message;  // empty when plausible; otherwise what is wrong, with numbers
};
DeformationVerdict judge(const DeformationCheck& check, const DeformationLimits& limits, const DeformationCheck& driving);

}  // namespace furrow
