#pragma once
// The params of the nodes that make an animation (face.expression_animation
// for a face model's expressions, mesh.morph_animation for a face's own
// morph targets): keyframes, or a captured performance played instead, and
// the reading of that performance at the graph's fps. A node adapter's
// helper (it takes the node's context).
#include <optional>

#include "graph/api/node.h"
#include "nodes/stages/performance/arkit_csv.h"

namespace furrow {

// keyframes, transition, hold, fps, performance, timecode_fps, clip, seconds.
NodeSpec& animation_params(NodeSpec& spec);

// The `performance` param's file resampled to `fps`, its first `seconds`,
// its readers' warnings logged; none when the param is ''.
std::optional<WeightTrack> performance_param(ComputeContext& ctx);

}  // namespace furrow
