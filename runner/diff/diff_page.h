#pragma once
// The page of `furrow diff A B`: DIR/index.html with what differs (vars,
// params, nodes, metrics side by side) and, for every picture output whose
// value differs, A's and B's pictures side by side (a sequence: its first,
// middle and last frames). The pictures are linked from the run folders
// (relative paths), not copied; the page needs no script.
//
//   const RunRecord a = read_run("A"), b = read_run("B");
//   write_diff_page("A_vs_B", "A", "B", a, b, diff_runs(a, b));
#include <filesystem>

#include "runner/diff/run_diff.h"

namespace furrow {

// Returns the page's path. Throws std::runtime_error when it cannot be written.
std::filesystem::path write_diff_page(const std::filesystem::path& dir, const std::filesystem::path& run_a,
                                      const std::filesystem::path& run_b, const RunRecord& record_a, const RunRecord& record_b,
                                      const RunDiff& diff);

}  // namespace furrow
