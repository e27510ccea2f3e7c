#pragma once
// An expression animation from keyframes: the weights hold at each key for
// `hold` frames, then ease to the next over `transition` frames with
// smoothstep (zero velocity at both keys, so the motion starts and stops
// like a face does rather than with the kinks of linear interpolation).
//
//   std::vector<Eigen::VectorXd> keys = {neutral, brow_raise, neutral, smile};
//   auto frames = keyframe_expressions(keys, 8, 2);  // 4 keys: 4·2 + 3·8 = 32 frames
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

// Throws std::invalid_argument for no keys, keys of different sizes, or
// negative counts, or when hold and transition are both 0 with several keys.
std::vector<Eigen::VectorXd> keyframe_expressions(const std::vector<Eigen::VectorXd>& keys, int transition, int hold);

}  // namespace furrow
