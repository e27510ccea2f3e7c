#include "nodes/adapters/shared/animation_params.h"

#include "nodes/stages/performance/performance_file.h"

namespace furrow {

const ParamBinding<AnimationParams>& animation_params() {
  using P = AnimationParams;
  static const auto b =
      ParamBinding<P>()
          .add("keyframes", &P::keyframes, "the expressions to pass through, in order")
          .add("transition", &P::transition, "frames strictly between two keyframes", 0, 100000)
          .add("hold", &P::hold, "frames each keyframe is held", 0, 100000)
          .add("fps", &P::fps, "frames per second (frame times)", 1e-3, 1e6)
          .path("performance", &P::performance,
                "an ARKit CSV (Live Link Face: Timecode, BlendShapeCount, EyeBlinkLeft, ...) or a .glb/.gltf with a clip "
                "of morph weights, to play instead of the keyframes ('' for none)")
          .add("timecode_fps", &P::timecode_fps, "a CSV performance's timecode rate (what its frame field counts)", 1e-3, 1e6)
          .add("clip", &P::clip, "a glTF performance's clip, by name ('': the first that moves morph weights)")
          .add("seconds", &P::seconds, "play the performance's first this many seconds (0: all)", 0, 1e9);
  return b;
}

std::optional<WeightTrack> performance_param(ComputeContext& ctx, const AnimationParams& p) {
  if (p.performance.empty()) return std::nullopt;
  std::vector<std::string> warnings;
  WeightTrack t = resample(read_performance(p.performance, {p.timecode_fps, p.clip}, warnings), p.fps);
  for (const std::string& w : warnings) ctx.log().warn(w);
  keep_first_seconds(t, p.seconds, p.fps);
  return t;
}

}  // namespace furrow
