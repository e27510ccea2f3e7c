// seq.split: a train/test split by frames, in blocks.
#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"

namespace furrow {

class SplitNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFrames{"frames"};
  static constexpr Out<Seq<AnyValue>> kTrain{"train"};
  static constexpr Out<Seq<AnyValue>> kTest{"test"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return NodeSpec("seq.split", "1",
                    "Splits a sequence into train and test frames. Frames are grouped in consecutive blocks (so a "
                    "test frame's near-duplicate neighbours do not sit in the training set) and a seeded random "
                    "choice of blocks, about `test_fraction` of the frames, becomes the test set. Order is kept.")
        .input(kFrames, "the sequence")
        .output(kTrain, "training frames")
        .output(kTest, "test frames")
        .output(kMetrics, "frames_train and frames_test")
        .param_float("test_fraction", 0.2, "share of frames in the test set", 0, 1)
        .param_int("block", 10, "frames per block", 1, 1e9)
        .param_int("seed", 1, "which blocks are test blocks", 0, 1e15);
  }
  void compute(ComputeContext& ctx) const override {
    auto seq = ctx.in(kFrames);
    const size_t n = seq->size(), block = size_t(ctx.params().get_int("block"));
    const size_t blocks = (n + block - 1) / block;
    std::vector<size_t> order(blocks);
    std::iota(order.begin(), order.end(), size_t(0));
    std::mt19937_64 rng(uint64_t(ctx.params().get_int("seed")));
    for (size_t i = blocks; i > 1; --i) std::swap(order[i - 1], order[size_t(rng() % i)]);  // portable shuffle
    const size_t test_blocks = size_t(std::lround(ctx.params().get_float("test_fraction") * double(blocks)));
    std::vector<uint8_t> is_test(blocks, 0);
    for (size_t i = 0; i < test_blocks; ++i) is_test[order[i]] = 1;
    auto train = std::make_shared<Sequence>(), test = std::make_shared<Sequence>();
    train->elem_type = test->elem_type = seq->elem_type;
    for (size_t i = 0; i < n; ++i) {
      Sequence& dst = is_test[i / block] ? *test : *train;
      dst.push_from(*seq, i);
      if (!seq->times.empty()) dst.times.push_back(seq->times[i]);
    }
    auto m = std::make_shared<Metrics>();
    m->set("frames_train", double(train->size()));
    m->set("frames_test", double(test->size()));
    ctx.out(kTrain, std::move(train));
    ctx.out(kTest, std::move(test));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(SplitNode);

}  // namespace furrow
