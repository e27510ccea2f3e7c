#pragma once
// OpenBLAS (libtorch's and CHOLMOD's BLAS on Debian) starts its own thread
// pool, as wide as the machine, when it loads, before main(); libtorch's
// intra-op threads, the engine's jobs and a training's ranks then compete
// with it. Setting its count afterwards (openblas_set_num_threads, which
// the learning code does) was measured not to be enough: with
// 2 ranks of the WEN (4 × 1024, batch 768), 1.44× one process with the
// pool, 1.79× with OPENBLAS_NUM_THREADS=1 from the start; one process of
// the VAE at 128², 140 against 150 maps/s.
//
// Called first in main(): where OPENBLAS_NUM_THREADS is unset, sets it to 1
// and runs this program again (execv of /proc/self/exe, the same argv), so
// that the pool is never made. A user's own setting is left alone.
namespace furrow {

void run_with_one_blas_thread(char** argv);

}  // namespace furrow
