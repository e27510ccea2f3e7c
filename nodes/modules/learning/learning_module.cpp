// The learning stages as a module of their own (lib/furrow/modules/
// learning.so): libtorch loads only when a graph or a cache entry names one
// of their types (nodes/adapters/builtin_module.cpp declares which).
#include <malloc.h>
#include <torch/version.h>

#include <cstdlib>

#include "graph/api/plugin.h"

FURROW_PLUGIN("learning", "VAE, WEN and wrinkle evaluation on libtorch (paper section 5)")
FURROW_LIBRARY_VERSION("libtorch", TORCH_VERSION);

namespace {

// Training allocates and frees the same large tensors every step. glibc's
// default moves its mmap threshold up as it sees large frees and trims the
// heap top back to the system, so the first epochs map, fault in and unmap
// their buffers every step (system time) and the rate depends on what the
// process allocated before: 10.7 maps/s at 256² in one run, 20.2 in the
// next (furrow-bench-learning). A fixed threshold at glibc's 64-bit maximum
// and a large trim threshold keep the buffers in the heap from the first
// step. A user's own MALLOC_* settings win.
const bool kAllocatorTuned = [] {
  if (!std::getenv("MALLOC_MMAP_THRESHOLD_")) mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  if (!std::getenv("MALLOC_TRIM_THRESHOLD_")) mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  return true;
}();

}  // namespace
