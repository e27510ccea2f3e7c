// furrow diff A B: two run folders compared (runner/diff/run_diff.h), the
// text on stdout and a page with both runs' pictures (runner/diff/diff_page.h).
#include <cstdio>
#include <filesystem>

#include "runner/cli.h"
#include "runner/diff/diff_page.h"
#include "runner/diff/run_diff.h"

namespace fs = std::filesystem;

namespace furrow::cli {

int cmd_diff(const DiffArgs& a) {
  RunRecord ra, rb;
  try {
    ra = read_run(a.a);
    rb = read_run(a.b);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow diff: %s\n", e.what());
    return kUsage;
  }
  const RunDiff d = diff_runs(ra, rb);
  const std::string na = fs::path(a.a).filename().string(), nb = fs::path(a.b).filename().string();
  std::fputs(format_diff(d, na, nb, a.all_metrics).c_str(), stdout);
  std::fflush(stdout);
  const fs::path out = a.out.empty() ? fs::path(a.b).parent_path() / (na + "_vs_" + nb) : fs::path(a.out);
  std::fprintf(stderr, "diff page: %s\n", write_diff_page(out, a.a, a.b, ra, rb, d).c_str());
  return kOk;
}

}  // namespace furrow::cli
