#pragma once
// Some rows of a Bernoulli draw for a whole [rows, ...] tensor (internal:
// libtorch): bit for bit what Tensor::bernoulli_(p, generator) gives those
// rows, leaving the generator where bernoulli_ leaves it, at a fraction of
// its cost. A rank of a data-parallel training needs the whole batch's
// dropout masks for its rows only (whole_batch.h); bernoulli_ draws every
// element through a call per number, which made a quarter of the WEN's step
// at batch 768 on 2 ranks. Here the generator's engine (libtorch's inline
// mt19937) runs in this loop, and the rows of the other ranks only advance it.
//
//   at::Generator g = training_generator(7);
//   torch::Tensor keep = bernoulli_rows(g, 0.8, {768, 1024}, 384, 384);   // rows 384 .. 767
#include <torch/torch.h>

namespace furrow {

// Rows [first, first + rows) of a float draw of shape `whole` (its first
// dimension the rows); the generator advanced past the whole draw.
torch::Tensor bernoulli_rows(at::Generator& generator, double p, at::IntArrayRef whole, int64_t first, int64_t rows);

}  // namespace furrow
