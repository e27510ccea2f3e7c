#include "base/io/one_blas_thread.h"

#include <cstdlib>
#include <unistd.h>

namespace furrow {

void run_with_one_blas_thread(char** argv) {
  if (std::getenv("OPENBLAS_NUM_THREADS")) return;
  ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
  char exe[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return;  // no /proc: go on with the pool
  ::execv(exe, argv);  // returns only when it failed: go on as we are
}

}  // namespace furrow
