// seq.split: a train/test split by frames, in blocks.
#include <algorithm>
#include <fmt/format.h>
#include <numeric>
#include <random>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"

namespace furrow {

namespace {

struct SplitOptions {
  double test_fraction = 0.2;
  int64_t block = 10;
  int64_t seed = 1;
};

const ParamBinding<SplitOptions>& split_params() {
  static const auto b = ParamBinding<SplitOptions>()
                            .add("test_fraction", &SplitOptions::test_fraction, "share of frames in the test set", 0, 1)
                            .add("block", &SplitOptions::block, "frames per block", 1, 1e9)
                            .add("seed", &SplitOptions::seed, "which blocks are test blocks", 0, 1e15);
  return b;
}

}  // namespace

class SplitNode final : public Node {
  static constexpr In<Seq<AnyValue>> kFrames{"frames"};
  static constexpr Out<Seq<AnyValue>> kTrain{"train"};
  static constexpr Out<Seq<AnyValue>> kTest{"test"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return split_params().declare(NodeSpec("seq.split", "1",
                                           "Splits a sequence into train and test frames. Frames are grouped in consecutive blocks (so a "
                                           "test frame's near-duplicate neighbours do not sit in the training set) and a seeded random "
                                           "choice of blocks, about `test_fraction` of the frames, becomes the test set. Order is kept.")
                                      .input(kFrames, "the sequence")
                                      .output(kTrain, "training frames")
                                      .output(kTest, "test frames")
                                      .output(kMetrics, "frames_train and frames_test"));
  }
  void compute(ComputeContext& ctx) const override {
    const SplitOptions o = split_params().read(ctx.params());
    auto seq = ctx.in(kFrames);
    const size_t n = seq->size(), block = size_t(o.block);
    const size_t blocks = (n + block - 1) / block;
    std::vector<size_t> order(blocks);
    std::iota(order.begin(), order.end(), size_t(0));
    std::mt19937_64 rng(uint64_t(o.seed));
    for (size_t i = blocks; i > 1; --i) std::swap(order[i - 1], order[size_t(rng() % i)]);  // portable shuffle
    const size_t test_blocks = size_t(std::lround(o.test_fraction * double(blocks)));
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
