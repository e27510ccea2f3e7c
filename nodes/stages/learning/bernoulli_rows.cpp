#include "nodes/stages/learning/bernoulli_rows.h"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/core/DistributionsHelper.h>
#include <mutex>

namespace furrow {

namespace {
// What CPUGeneratorImpl::random64 does (two engine numbers, the first the
// high half), on a copy of its engine that the compiler can inline.
struct InlineEngine {
  at::mt19937 engine;
  uint64_t random64() {
    const uint64_t high = engine(), low = engine();
    return (high << 32) | low;
  }
  uint32_t random() { return engine(); }  // CPUGeneratorImpl::random's; the double draw never calls it
  void skip(int64_t draws) {              // `draws` random64 calls' worth, unused
    for (int64_t i = 0; i < 2 * draws; ++i) (void)engine();
  }
};
}  // namespace

torch::Tensor bernoulli_rows(at::Generator& generator, double p, at::IntArrayRef whole, int64_t first, int64_t rows) {
  TORCH_CHECK(!whole.empty() && first >= 0 && rows >= 0 && first + rows <= whole[0], "bernoulli_rows: rows outside the draw");
  std::vector<int64_t> shape(whole.begin(), whole.end());
  const int64_t per_row = c10::multiply_integers(shape.begin() + 1, shape.end());
  shape[0] = rows;
  torch::Tensor out = torch::empty(shape, torch::kFloat);
  auto* impl = generator.get<at::CPUGeneratorImpl>();
  std::lock_guard<std::mutex> lock(generator.mutex());  // as bernoulli_ does
  InlineEngine e{impl->engine()};
  // bernoulli_'s own per-element draw (libtorch's distribution), in its order: element by element.
  at::bernoulli_distribution<double> bernoulli(p);
  e.skip(first * per_row);
  float* o = out.data_ptr<float>();
  for (int64_t i = 0, n = rows * per_row; i < n; ++i) o[i] = static_cast<float>(bernoulli(&e));
  e.skip((whole[0] - first - rows) * per_row);
  impl->set_engine(e.engine);
  return out;
}

}  // namespace furrow
