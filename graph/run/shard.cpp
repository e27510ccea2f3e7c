#include "graph/run/shard.h"

#include <stdexcept>

namespace furrow {

WorkSelection shard_selection(const Plan& plan, const std::vector<bool>& pending, size_t index, size_t count,
                              size_t frames_per_chunk) {
  if (count == 0 || index >= count) throw std::invalid_argument("a shard is I/N with 0 <= I < N");
  const size_t n = plan.nodes.size();
  // waits[i]: node i reads, directly or not, a pending foreach node's sequence.
  std::vector<bool> waits(n, false);
  for (size_t i = 0; i < n; ++i)  // plan order is upstream first
    for (size_t d : plan.nodes[i].deps)
      if (waits[d] || (pending[d] && plan.nodes[d].foreach())) waits[i] = true;
  WorkSelection only(n);
  size_t rank = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!pending[i] || waits[i]) continue;
    if (plan.nodes[i].foreach()) only.select(i, FrameChunks{frames_per_chunk == 0 ? 1 : frames_per_chunk, index, count});
    else if (rank++ % count == index) only.select(i);
  }
  return only;
}

}  // namespace furrow
