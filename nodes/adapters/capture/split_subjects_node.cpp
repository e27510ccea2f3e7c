// capture.split_subjects: whole subjects held out of the learning, so that
// what it keeps on faces it never saw can be measured (the paper's Fig. 14;
// a split by frames tests other performances of the training subjects).
#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <set>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/face_frame_value.h"

namespace furrow {

namespace {

struct SplitSubjectsOptions {
  int64_t held_out = 0;
  std::vector<std::string> subjects = {};
};

const ParamBinding<SplitSubjectsOptions>& split_subjects_params() {
  static const auto b =
      ParamBinding<SplitSubjectsOptions>()
          .add("held_out", &SplitSubjectsOptions::held_out, "how many subjects to hold out: the last ones", 0, 1e6)
          .add("subjects", &SplitSubjectsOptions::subjects, "the subjects to hold out, by name (instead of the last ones)");
  return b;
}

}  // namespace

class SplitSubjectsNode final : public Node {
  static constexpr In<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr OptionalIn<Seq<AnyValue>> kMaps{"maps"};
  static constexpr Out<Seq<FaceFrameValue>> kCapturedFrames{"captured_frames"};
  static constexpr Out<Seq<AnyValue>> kCapturedMaps{"captured_maps"};
  static constexpr Out<Seq<FaceFrameValue>> kHeldOutFrames{"held_out_frames"};
  static constexpr Out<Seq<AnyValue>> kHeldOutMaps{"held_out_maps"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return split_subjects_params().declare(
        NodeSpec("capture.split_subjects", "1",
                 "Holds whole subjects out: the frames (and the maps paired with them, frame by frame) of the last "
                 "`held_out` subjects (in the order the frames first name them), or of the subjects named, go to the "
                 "held-out outputs, the rest to the captured ones. Order is kept. With held_out 0 and no names, "
                 "everything is captured. The first subjects stay captured, so a graph's reference (subject 0) is one "
                 "the learning saw.")
            .input(kFrames, "the frames, each naming its subject")
            .input(kMaps, "values paired with the frames (e.g. their wrinkle maps)")
            .output(kCapturedFrames, "frames of the subjects the learning sees")
            .output(kCapturedMaps, "their maps (empty without the maps input)")
            .output(kHeldOutFrames, "frames of the held-out subjects")
            .output(kHeldOutMaps, "their maps")
            .output(kMetrics, "subjects_captured, subjects_held_out, frames_captured, frames_held_out"));
  }
  void compute(ComputeContext& ctx) const override {
    const SplitSubjectsOptions o = split_subjects_params().read(ctx.params());
    auto frames = ctx.in(kFrames);
    std::shared_ptr<const Sequence> maps = ctx.has(kMaps) ? ctx.in(kMaps) : nullptr;
    if (maps && maps->size() != frames->size())
      throw std::runtime_error(fmt::format("input 'maps' has {} items for {} frames: they must pair up", maps->size(), frames->size()));
    // Each frame's subject, read once (frames in the cache load when read).
    std::vector<std::string> subject_of(frames->size()), subjects;  // subjects: in order of first appearance
    for (size_t i = 0; i < frames->size(); ++i) {
      subject_of[i] = frames->item<FaceFrameValue>(i)->frame.subject;
      if (std::find(subjects.begin(), subjects.end(), subject_of[i]) == subjects.end()) subjects.push_back(subject_of[i]);
    }
    std::set<std::string> held;
    const auto named = o.subjects;
    if (!named.empty()) {
      for (const std::string& s : named) {
        if (std::find(subjects.begin(), subjects.end(), s) == subjects.end())
          throw std::runtime_error(fmt::format("param 'subjects': no frame is of subject '{}' (the frames' subjects: {})", s,
                                               fmt::join(subjects, ", ")));
        held.insert(s);
      }
    } else {
      const size_t count = size_t(o.held_out);
      if (count > 0 && count >= subjects.size())
        throw std::runtime_error(fmt::format("param 'held_out' is {}, but the frames have {} subjects: none would be left to learn from",
                                             count, subjects.size()));
      held.insert(subjects.end() - long(count), subjects.end());
    }
    auto make = [](const std::string& type) {
      auto s = std::make_shared<Sequence>();
      s->elem_type = type;
      return s;
    };
    auto cf = make(frames->elem_type), hf = make(frames->elem_type);
    auto cm = make(maps ? maps->elem_type : "any"), hm = make(maps ? maps->elem_type : "any");
    for (size_t i = 0; i < frames->size(); ++i) {
      const bool out = held.count(subject_of[i]) > 0;
      Sequence& f = out ? *hf : *cf;
      f.push_from(*frames, i);
      if (!frames->times.empty()) f.times.push_back(frames->times[i]);
      if (maps) {
        Sequence& m = out ? *hm : *cm;
        m.push_from(*maps, i);
        if (!maps->times.empty()) m.times.push_back(maps->times[i]);
      }
    }
    auto m = std::make_shared<Metrics>();
    m->set("subjects_captured", double(subjects.size() - held.size()));
    m->set("subjects_held_out", double(held.size()));
    m->set("frames_captured", double(cf->size()));
    m->set("frames_held_out", double(hf->size()));
    if (!held.empty()) ctx.log().info(fmt::format("held out: {}", fmt::join(held, ", ")));
    ctx.out(kCapturedFrames, std::move(cf));
    ctx.out(kCapturedMaps, std::move(cm));
    ctx.out(kHeldOutFrames, std::move(hf));
    ctx.out(kHeldOutMaps, std::move(hm));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(SplitSubjectsNode);

}  // namespace furrow
