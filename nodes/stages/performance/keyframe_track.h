#pragma once
// Keyframes written as Furrow writes them ('browDown_L=1+browDown_R=1',
// 'neutral') as a weight track over the names they mention, eased between
// keys as face.expression_animation eases them (face_model/expression_animation.h):
// what drives a face by its own morph targets rather than a face model's
// expressions.
//
//   WeightTrack t = keyframe_track({"neutral", "jawOpen=1"}, 6, 3, 30);  // 3 + 6 + 3 frames
//
// Plain C++/Eigen; no engine dependency.
#include <string>
#include <vector>

#include "nodes/stages/performance/arkit_csv.h"

namespace furrow {

// Throws std::invalid_argument naming the keyframe: a weight that is not
// name=number, an empty name; and keyframe_expressions' errors.
WeightTrack keyframe_track(const std::vector<std::string>& keyframes, int transition, int hold, double fps);

}  // namespace furrow
