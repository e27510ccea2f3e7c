#pragma once
// The skin layout of a face model (strain_wrinkles.h: SkinLayout) from its
// mean face and 68 landmarks: the pattern on the mean face's points (the same
// skin for every subject), the regions' depths (face_regions.h), the sides
// for asymmetry, the nasolabial folds as fold zones with their crease lines,
// and the crests' origin between the eyes. A model without the landmarks
// gets the empty layout (one region, the pattern on each subject's face).
//
//   const SkinLayout layout = skin_layout(model);
//   Eigen::VectorXd d = strain_wrinkles(model.neutral, neutral, face, params, traits, nullptr, layout);
//
// Plain Eigen; no engine dependency.
#include <map>
#include <string>

#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"

namespace furrow {

// Furrow depth per region relative to the average, calibrated against real
// captured detail (docs/wrinkle-model.md); regions not named keep 1.
const std::map<std::string, double>& region_depth_calibration();

SkinLayout skin_layout(const FaceModel& model);

}  // namespace furrow
