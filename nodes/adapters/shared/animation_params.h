#pragma once
// The params of the nodes that make an animation (face.expression_animation
// for a face model's expressions, mesh.morph_animation for a face's own
// morph targets): keyframes, or a captured performance played instead, and
// the reading of that performance at the graph's fps. A node adapter's
// helper (it takes the node's context).
#include <optional>
#include <string>
#include <vector>

#include "graph/api/node.h"
#include "graph/api/param_binding.h"
#include "nodes/stages/performance/arkit_csv.h"

namespace furrow {

struct AnimationParams {
  std::vector<std::string> keyframes{"neutral"};
  int transition = 8;
  int hold = 2;
  double fps = 30;
  std::string performance;
  double timecode_fps = 60;
  std::string clip;
  double seconds = 0;
};

// keyframes, transition, hold, fps, performance, timecode_fps, clip, seconds.
const ParamBinding<AnimationParams>& animation_params();

// The `performance` file resampled to `fps`, its first `seconds`, its
// readers' warnings logged; none when `performance` is ''.
std::optional<WeightTrack> performance_param(ComputeContext& ctx, const AnimationParams& p);

}  // namespace furrow
