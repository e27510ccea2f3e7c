// capture.synthesize and capture.ingest: the capture stages that write or
// decode video, built into the video module (nodes/modules/video/video_module.cpp) with
// OpenCV's video I/O, which the rest of Furrow does not load.
#include <fmt/format.h>

#include "base/io/attempt_folder.h"
#include "base/io/publish_folder.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/wrinkle_node_params.h"
#include "nodes/stages/capture/capture.h"
#include "nodes/stages/capture/synthetic_capture.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"

namespace furrow {
namespace fs = std::filesystem;

namespace {
const ParamBinding<SyntheticCaptureOptions>& capture_params() {
  using O = SyntheticCaptureOptions;
  static const auto binding = ParamBinding<O>()
      .add("seconds", &O::seconds, "duration per subject", 0.05, 3600)
      .add("fps", &O::fps, "capture frame rate", 1, 1000)
      .add("video_width", &O::video_width, "video width", 16, 4096)
      .add("video_height", &O::video_height, "video height", 16, 4096)
      .add("expressions", &O::expressions, "expressions performed (empty: all)")
      .add("bilateral", &O::bilateral, "also perform both sides of every sided pair at once (browDown_L + browDown_R)")
      .add("gestures", &O::gestures,
           "more performances, each an entry of name=weight pairs joined by '+' (e.g. a full brow raise "
           "browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R)")
      .choice("protocol", &O::protocol, {"session", "random"},
              "session: every subject performs every expression, pair and gesture, in a shuffled order, again and again; "
              "random: independent random expression targets")
      .add("opening", &O::opening,
           "performances every session opens with, in order, at max_weight, before the shuffled script (session "
           "protocol): a standard set every subject shows; entries as in gestures")
      .add("keyframe_interval", &O::keyframe_interval, "seconds between expression targets", 0.05, 60)
      .add("max_active", &O::max_active, "expressions active at once", 1, 10)
      .add("max_weight", &O::max_weight, "largest expression weight", 0, 2)
      .add("seed", &O::seed, "trajectory seed", 0, 1e15)
      .add("age", &O::age, "every subject's age in years when the ages input is unconnected", 10, 95)
      .add("sessions", &O::sessions,
           "sessions per subject (folders s00a, s00b, ... of one subject), session_years apart in age around the "
           "subject's, sharing its seconds", 1, 26)
      .add("session_years", &O::session_years, "years between a subject's sessions", 0, 80);
  return binding;
}

// capture.ingest's params: where to read from (when the captures input is
// unconnected), then the ingest's own options.
struct IngestParams {
  std::string source;
  IngestOptions ingest;
};

const ParamBinding<IngestParams>& ingest_params() {
  using P = IngestParams;
  using O = IngestOptions;
  static const auto binding =
      ParamBinding<P>()
          .path("source", &P::source, "a capture folder or a video file, when the captures input is unconnected")
          .add("fps", &P::ingest, &O::fps, "target frame rate (the paper: 10 fps)", 0.01, 1000)
          .add("thumbnail_width", &P::ingest, &O::thumbnail_width, "thumbnail width in pixels (0: none)", 0, 4096)
          .add("max_frames", &P::ingest, &O::max_frames, "keep at most this many frames (0: all)", 0, 1e9)
          .add("strict", &P::ingest, &O::strict,
               "a plain video that decodes short (cut, or frames the decoder skipped) is an error rather than a warning");
  return binding;
}
}  // namespace

class SynthesizeCaptureNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr In<Matrix> kIdentities{"identities"};
  static constexpr OptionalIn<Vector> kAges{"ages"};
  static constexpr Out<Path> kCaptures{"captures"};

 public:
  static NodeSpec describe() {
    NodeSpec s("capture.synthesize", std::string("7.") + kWrinkleModelVersion,
               "Synthetic captures with ground truth: each subject (a row of identities) performs smooth "
               "expression trajectories (a session script through every expression, or random targets); writes capture folders (video via OpenCV's VideoWriter, per-frame coarse "
               "and detailed positions, true weights) under the node's work folder.");
    s.input(kModel, "the face model")
        .input(kIdentities, "one row of identity weights per subject")
        .input(kAges, "each subject's age in years (default: the age param for all)")
        .output(kCaptures, "the folder holding captures.yaml and one capture folder per subject");
    return wrinkle_params().declare(capture_params().declare(s));
  }
  void compute(ComputeContext& ctx) const override {
    auto model = ctx.in(kModel);
    auto ids = ctx.in(kIdentities);
    SyntheticCaptureOptions o = capture_params().read(ctx.params());
    o.wrinkles = wrinkle_params().read(ctx.params());
    o.face_model_reference = model->model.name;
    if (ctx.has(kAges)) {
      const Eigen::VectorXd a = ctx.in(kAges)->value;
      o.ages.assign(a.data(), a.data() + a.size());
    }
    // Written in this attempt's own folder, then renamed into place: a crash
    // leaves no half folder under the final name, and two processes making
    // it at once (a cache on a filesystem without locks across clients)
    // never write one file, nor move a folder the other's reader is in.
    const fs::path final_dir = ctx.work_dir() / "captures";
    const AttemptFolder attempt(ctx.work_dir() / "attempts", AttemptFolder::OnExit::Remove);
    write_synthetic_captures(attempt.path() / "captures", model->model, ids->value, o, [&](int done, int total) {
      ctx.check_cancelled();
      ctx.progress().update(done, total, "frames");
    });
    if (publish_folder(attempt.path() / "captures", final_dir) == Published::KeptTheSame)
      ctx.log().info(final_dir.string() + " was there already, the same files (made at once elsewhere, or before a crash)");
    ctx.out(kCaptures, std::make_shared<Path>(final_dir));
  }
};
FURROW_NODE(SynthesizeCaptureNode);

class IngestCaptureNode final : public Node {
  static constexpr OptionalIn<Path> kCaptures{"captures"};
  static constexpr Out<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr Out<Mesh> kTopology{"topology"};

 public:
  static NodeSpec describe() {
    return ingest_params().declare(
        NodeSpec("capture.ingest", "1",
                 "Reads a capture folder, a folder of captures, or a plain video (frames only): decodes the video "
                 "with OpenCV, resamples to a target rate, pairs each kept frame with its meshes and computes "
                 "displacement = (detailed − coarse) · coarse normal.")
            .input(kCaptures, "the capture (default: the source param)")
            .output(kFrames, "the kept frames, with their times")
            .output(kTopology, "the shared topology with UVs (empty for a plain video)"));
  }
  void compute(ComputeContext& ctx) const override {
    const IngestParams p = ingest_params().read(ctx.params());
    const IngestOptions& o = p.ingest;
    fs::path src;
    if (auto c = ctx.in(kCaptures)) src = c->value;
    else
      src = p.source;
    if (src.empty()) throw std::runtime_error("connect 'captures' or set the 'source' param");
    if (!fs::exists(src)) throw std::runtime_error(src.string() + ": does not exist");
    // Each frame goes to the cache as it is decoded: a long capture is never held.
    size_t kept = 0;
    IngestResult r = ingest_capture(
        src, o,
        [&](int done, int total) {
          ctx.check_cancelled();
          ctx.progress().update(done, total, "decoding");
        },
        [&](CaptureFrame&& f) {
          auto v = std::make_shared<FaceFrameValue>();
          const double time = f.time;
          v->frame = std::move(f);
          ctx.append_frame(kFrames, std::move(v), time);
          ++kept;
        });
    if (kept == 0) throw std::runtime_error(src.string() + ": no frame kept");
    for (const VideoCheck& v : r.damaged) ctx.log().warn(v.describe() + " (" + ctx.set_advice("strict", "true") + " makes this an error)");
    ctx.log().info(fmt::format("{}: {} source frames -> {} frames at {} fps", src.string(), r.source_frames, kept, o.fps));
    auto topo = std::make_shared<Mesh>();
    topo->mesh = r.topology;
    ctx.out(kTopology, std::move(topo));
  }
};
FURROW_NODE(IngestCaptureNode);

}  // namespace furrow
