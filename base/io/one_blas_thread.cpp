#include "base/io/one_blas_thread.h"

#include <cstdlib>
#include <unistd.h>

#include "base/io/this_process.h"

namespace furrow {

void run_with_one_blas_thread(char** argv) {
  if (std::getenv("OPENBLAS_NUM_THREADS")) return;
  ::setenv("OPENBLAS_NUM_THREADS", "1", 1);
  const std::string exe = this_executable().string();
  if (exe.empty()) return;     // no /proc: go on with the pool
  ::execv(exe.c_str(), argv);  // returns only when it failed: go on as we are
}

}  // namespace furrow
