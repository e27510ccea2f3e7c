// Frame-sequence utilities: make a sequence of numbers, take a slice of a
// sequence (e.g. a train/test split by frames), pick one frame, count frames.
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/sequence.h"

namespace furrow {

namespace {

struct RangeOptions {
  int64_t count = 10;
  double start = 0;
  double step = 1;
  double fps = 30;
};

const ParamBinding<RangeOptions>& range_params() {
  static const auto b = ParamBinding<RangeOptions>()
                            .add("count", &RangeOptions::count, "number of frames", 0, 1e9)
                            .add("start", &RangeOptions::start, "first value")
                            .add("step", &RangeOptions::step, "increment between frames")
                            .add("fps", &RangeOptions::fps, "frame rate used for the frame times", 1e-6, 1e6);
  return b;
}

}  // namespace

class RangeNode final : public Node {
  static constexpr Out<Seq<Scalar>> kValues{"values"};

 public:
  static NodeSpec describe() {
    return range_params().declare(
        NodeSpec("seq.range", "1", "A sequence of `count` numbers start, start+step, ...; frame times are index/fps.")
            .output(kValues, "the numbers, one per frame"));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
    const RangeOptions o = range_params().read(p);
    facts_of(out, kValues).frames = size_t(o.count);
  }
  void compute(ComputeContext& ctx) const override {
    const RangeOptions o = range_params().read(ctx.params());
    auto n = size_t(o.count);
    std::vector<ValuePtr> items;
    std::vector<double> times;
    for (size_t i = 0; i < n; ++i) {
      items.push_back(std::make_shared<Scalar>(o.start + double(i) * o.step));
      times.push_back(double(i) / o.fps);
    }
    ctx.out(kValues, std::make_shared<Sequence>("scalar", std::move(items), std::move(times)));
  }
};
FURROW_NODE(RangeNode);

namespace {

struct SliceOptions {
  int64_t start = 0;
  int64_t stop = -1;
  int64_t step = 1;
};

const ParamBinding<SliceOptions>& slice_params() {
  static const auto b = ParamBinding<SliceOptions>()
                            .add("start", &SliceOptions::start, "first frame", 0, 1e12)
                            .add("stop", &SliceOptions::stop, "one past the last frame; -1 for the end", -1, 1e12)
                            .add("step", &SliceOptions::step, "take every step-th frame", 1, 1e12);
  return b;
}

}  // namespace

class SliceNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFrames{"frames"};
  static constexpr Out<Seq<AnyValue>> kFramesOut{"frames"};

 public:
  static NodeSpec describe() {
    return slice_params().declare(NodeSpec("seq.slice", "1",
                                           "Frames start, start+step, ... before stop (Python slice rules; stop -1 = to the end). "
                                           "Two slices make a train/test split by frames.")
                                      .input(kFrames, "the sequence to slice")
                                      .output(kFramesOut, "the selected frames, in order, with their times"));
  }
  void infer(const Params& p, const FactsByPort& in, FactsByPort& out) const override {
    const SliceOptions o = slice_params().read(p);
    const StaticFacts* given = facts_of(in, kFrames);
    if (!given) return;
    StaticFacts f = *given;
    if (f.frames) {
      const size_t start = size_t(o.start), step = size_t(o.step);
      const size_t stop = o.stop < 0 ? *f.frames : std::min(*f.frames, size_t(o.stop));
      f.frames = stop > start ? (stop - start + step - 1) / step : 0;
    }
    facts_of(out, kFramesOut) = f;
  }
  void compute(ComputeContext& ctx) const override {
    const SliceOptions o = slice_params().read(ctx.params());
    auto in = ctx.in(kFrames);
    size_t start = size_t(o.start), step = size_t(o.step);
    size_t stop = o.stop < 0 ? in->size() : std::min(in->size(), size_t(o.stop));
    auto out = std::make_shared<Sequence>();
    out->elem_type = in->elem_type;
    for (size_t i = start; i < stop; i += step) {
      out->push_from(*in, i);
      if (!in->times.empty()) out->times.push_back(in->times[i]);
    }
    ctx.out(kFramesOut, std::move(out));
  }
};
FURROW_NODE(SliceNode);

namespace {

struct ItemOptions {
  int64_t index = 0;
};

const ParamBinding<ItemOptions>& item_params() {
  static const auto b = ParamBinding<ItemOptions>().add("index", &ItemOptions::index, "which frame", -1e12, 1e12);
  return b;
}

}  // namespace

class ItemNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFrames{"frames"};
  static constexpr Out<AnyValue> kItem{"item"};

 public:
  static NodeSpec describe() {
    return item_params().declare(NodeSpec("seq.item", "1", "One frame of a sequence, by index (negative counts from the end).")
                                     .input(kFrames, "the sequence")
                                     .output(kItem, "the frame"));
  }
  void compute(ComputeContext& ctx) const override {
    const ItemOptions o = item_params().read(ctx.params());
    auto in = ctx.in(kFrames);
    const int64_t n = int64_t(in->size()), i = o.index;
    const int64_t k = i < 0 ? n + i : i;
    if (k < 0 || k >= n) throw std::runtime_error("index " + std::to_string(i) + " is outside the " + std::to_string(n) + " frames");
    ctx.out(kItem, in->at(size_t(k)));
  }
};
FURROW_NODE(ItemNode);

class LengthNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFrames{"frames"};
  static constexpr Out<Int> kCount{"count"};

 public:
  static NodeSpec describe() {
    return NodeSpec("seq.length", "1", "The number of frames in a sequence.")
        .input(kFrames, "any sequence")
        .output(kCount, "its length");
  }
  void compute(ComputeContext& ctx) const override {
    ctx.out(kCount, std::make_shared<Int>(int64_t(ctx.in(kFrames)->size())));
  }
};
FURROW_NODE(LengthNode);

// One value as many times as another sequence has frames, with its times:
// what a sequence node that pairs frames (transfer.wrinkles: target frames
// with reference frames) takes when one side does not change (one target
// expression under several sampled wrinkle maps, Fig. 13).
class RepeatNode final : public Node {
  static constexpr In<AnyValue> kValue{"value"};
  static constexpr In<Seq<AnyValue>> kLike{"like"};
  static constexpr Out<Seq<AnyValue>> kFrames{"frames"};

 public:
  static NodeSpec describe() {
    return NodeSpec("seq.repeat", "1", "One value repeated once per frame of `like` (its frame times too).")
        .input(kValue, "the value")
        .input(kLike, "as many frames as this")
        .output(kFrames, "the value, once per frame of `like`");
  }
  void compute(ComputeContext& ctx) const override {
    const ValuePtr v = ctx.in(kValue);
    const auto like = ctx.in(kLike);
    auto out = std::make_shared<Sequence>();
    out->elem_type = v->type_name();
    for (size_t i = 0; i < like->size(); ++i) out->push_back(v);
    out->times = like->times;
    ctx.out(kFrames, std::move(out));
  }
};
FURROW_NODE(RepeatNode);

class ConcatNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFirst{"first"};
  static constexpr In<Seq<AnyValue>> kSecond{"second"};
  static constexpr Out<Seq<AnyValue>> kFrames{"frames"};

 public:
  static NodeSpec describe() {
    return NodeSpec("seq.concat", "2",
                    "Two sequences one after the other (the first's frames, then the second's), e.g. two faces' "
                    "results to compare as one set, or one route's frames and another's where only one has any. Frame "
                    "times are kept when both have them (an empty one has none to lose).")
        .input(kFirst, "the first frames")
        .input(kSecond, "the frames after them, of the same type")
        .output(kFrames, "both");
  }
  void compute(ComputeContext& ctx) const override {
    auto a = ctx.in(kFirst), b = ctx.in(kSecond);
    if (a->size() && b->size() && a->elem_type != b->elem_type)
      throw std::runtime_error("input 'first' holds " + a->elem_type + ", 'second' " + b->elem_type);
    auto out = std::make_shared<Sequence>();
    out->elem_type = a->size() ? a->elem_type : b->elem_type;
    const bool times = (a->size() || b->size()) && (!a->size() || !a->times.empty()) && (!b->size() || !b->times.empty());
    for (const Sequence* s : {a.get(), b.get()})
      for (size_t i = 0; i < s->size(); ++i) {
        out->push_from(*s, i);
        if (times) out->times.push_back(s->times[i]);
      }
    ctx.out(kFrames, std::move(out));
  }
};
FURROW_NODE(ConcatNode);

}  // namespace furrow
