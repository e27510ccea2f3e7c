// video.encode: a sequence of images (per-frame renders) as a video.
#include <fmt/format.h>

#include "base/io/attempt_folder.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/image_value_conversion.h"
#include "nodes/stages/video/video_encoding.h"
#include "nodes/values/image.h"
#include "nodes/values/video.h"

namespace furrow {

namespace {

struct VideoEncodeOptions {
  double fps = 0;
  int64_t quality = 90;
};

const ParamBinding<VideoEncodeOptions>& video_encode_params() {
  static const auto b =
      ParamBinding<VideoEncodeOptions>()
          .add("fps", &VideoEncodeOptions::fps, "frames per second (0: from the sequence's frame times, else 30)", 0, 1000)
          .add("quality", &VideoEncodeOptions::quality, "JPEG quality of OpenCV's own writer (used where OpenCV has no FFmpeg backend)", 1,
               100);
  return b;
}

}  // namespace

class VideoEncodeNode final : public Node {
  static constexpr In<Seq<Image>> kImages{"images"};
  static constexpr Out<Video> kVideo{"video"};

 public:
  static NodeSpec describe() {
    return video_encode_params().declare(
        NodeSpec("video.encode", "1",
                 "Encodes a sequence of images of one size as a Motion-JPEG AVI (through OpenCV's FFmpeg backend, "
                 "else its own writer; plays back with OpenCV, ffmpeg or VLC; the same bytes for the same frames).")
            .input(kImages, "the frames, in order")
            .output(kVideo, "the video (exports as .avi)"));
  }
  void compute(ComputeContext& ctx) const override {
    const VideoEncodeOptions o = video_encode_params().read(ctx.params());
    auto seq = ctx.in(kImages);
    double fps = o.fps;
    if (fps == 0) {
      fps = 30;
      if (seq->times.size() >= 2 && seq->times.back() > seq->times.front())
        fps = double(seq->times.size() - 1) / (seq->times.back() - seq->times.front());
    }
    // Frames are read one at a time: a long sequence is never held.
    auto v = std::make_shared<Video>();
    auto frame_at = [&](size_t i) {
      ctx.check_cancelled();
      ctx.progress().update(double(i), double(seq->size()), "frames");
      cv::Mat m = mat_from_image(*seq->item<Image>(i));
      if (i == 0) v->width = m.cols, v->height = m.rows;
      return m;
    };
    try {
      // OpenCV writes a file: this attempt's own (two processes encoding one key
      // at once, on a cache without locks across clients, never share it).
      const AttemptFolder attempt(ctx.work_dir() / "attempts", AttemptFolder::OnExit::Remove);
      v->avi = encode_mjpeg_avi(seq->size(), frame_at, fps, attempt.path() / "encoding.avi", int(o.quality));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("input 'images': {}", e.what()));
    }
    v->frames = int(seq->size()), v->fps = fps;
    ctx.log().info(v->summary());
    ctx.out(kVideo, std::move(v));
  }
};
FURROW_NODE(VideoEncodeNode);

}  // namespace furrow
