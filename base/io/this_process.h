#pragma once
// Where this process runs and what it is, for the code that starts copies
// of itself (Slurm jobs, a node's other ranks, the one-BLAS-thread re-exec)
// or records where it ran.
//
//   const auto exe = this_executable();   // /usr/local/bin/furrow; empty without /proc
//   record.host = host_name();            // "node7"; "?" when the name cannot be read
#include <filesystem>
#include <string>

namespace furrow {

// The running executable (/proc/self/exe); empty where it cannot be read.
std::filesystem::path this_executable();
// This machine's name (gethostname); "?" where it cannot be read.
std::string host_name();

}  // namespace furrow
