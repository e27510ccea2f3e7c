#include "nodes/adapters/shared/animation_params.h"

#include "nodes/stages/performance/performance_file.h"

namespace furrow {

NodeSpec& animation_params(NodeSpec& spec) {
  return spec.param_strings("keyframes", {"neutral"}, "the expressions to pass through, in order")
      .param_int("transition", 8, "frames strictly between two keyframes", 0, 100000)
      .param_int("hold", 2, "frames each keyframe is held", 0, 100000)
      .param_float("fps", 30, "frames per second (frame times)", 1e-3, 1e6)
      .param_path("performance", std::string(""),
                  "an ARKit CSV (Live Link Face: Timecode, BlendShapeCount, EyeBlinkLeft, ...) or a .glb/.gltf with a clip "
                  "of morph weights, to play instead of the keyframes ('' for none)")
      .param_float("timecode_fps", 60, "a CSV performance's timecode rate (what its frame field counts)", 1e-3, 1e6)
      .param_string("clip", std::string(""), "a glTF performance's clip, by name ('': the first that moves morph weights)")
      .param_float("seconds", 0, "play the performance's first this many seconds (0: all)", 0, 1e9);
}

std::optional<WeightTrack> performance_param(ComputeContext& ctx) {
  const std::string file = ctx.params().get_string("performance");
  if (file.empty()) return std::nullopt;
  const double fps = ctx.params().get_float("fps");
  std::vector<std::string> warnings;
  WeightTrack t = resample(read_performance(file, {ctx.params().get_float("timecode_fps"), ctx.params().get_string("clip")}, warnings), fps);
  for (const std::string& w : warnings) ctx.log().warn(w);
  keep_first_seconds(t, ctx.params().get_float("seconds"), fps);
  return t;
}

}  // namespace furrow
