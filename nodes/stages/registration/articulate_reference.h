#pragma once
// The markerless search's reference bent by its own expressions to the
// face it was laid on: a face scanned with its jaw open or its eyes closed
// is not fitted by a reference with them shut and open, whose chin and
// lower lip then land on the open mouth's lips (ICT people with jawOpen:
// 1.0 cm off on average, 4.4 at worst). Each articulation (the reference's
// jawOpen, eyeBlink_L, ...) is tried in turn at weights 0.25 to 1, the
// alignment refined from the found one for each (align_unmarked.h's
// refine_unmarked), and the weight kept where the reference and the face
// agree best about the part it moves (both ways: the reference's part on
// the face, the face's there on the reference), if by a margin over the
// unbent reference and with the rest of the inner face fitting as well.
//
//   ArticulatedReference a = articulate_reference(ref_F, ref_V, {{"jawOpen", dJaw}}, F, V, SurfaceLocator(F, V), found, search);
//   a.positions;      // ref_V + 0.75 dJaw, say: the reference to register
//   a.weights[0];     // 0.75
//   a.alignment;      // its similarity onto the face, refined
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "nodes/stages/registration/align_unmarked.h"
#include "base/geometry/surface_locator.h"

namespace furrow {

struct ReferenceArticulation {
  std::string name;         // the reference's expression (for reports)
  Eigen::MatrixX3d delta;   // its displacement at weight 1, per reference vertex
};

struct ArticulatedReference {
  Eigen::MatrixX3d positions;    // the reference bent by the chosen weights
  std::vector<double> weights;   // per articulation, 0 to 1
  UnmarkedAlignment alignment;   // the found one refined for the bent reference (as found where all weights are 0)
};

// An articulation's weight must agree this much better (0-1) than the
// reference without it to be kept, and may fit the inner face this much
// worse at most.
constexpr double kArticulationMargin = 0.01;

// `found`: the unbent reference's alignment onto the target (align_unmarked's,
// or refined from given landmarks), with `options` its search's (the focus:
// the inner face); `target`: the target's locator (F, V's). Throws
// std::invalid_argument for a delta of another size than the reference.
ArticulatedReference articulate_reference(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                          const std::vector<ReferenceArticulation>& articulations, const Eigen::MatrixX3i& target_F,
                                          const Eigen::MatrixX3d& target_V, const SurfaceLocator& target,
                                          const UnmarkedAlignment& found, const UnmarkedAlignmentOptions& options);

}  // namespace furrow
