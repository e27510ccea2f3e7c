// furrow report DIR, and the page every run writes.
#include <cstdio>
#include <filesystem>

#include "graph/store/cache.h"
#include "runner/cli.h"
#include "runner/graph_setup.h"
#include "runner/report/report.h"

namespace fs = std::filesystem;

namespace furrow::cli {

namespace {

report::ReportOptions options_for(const Common& c) {
  report::ReportOptions o;
  o.cache_root = default_cache_root(c.cache);
  o.warn = [](const std::string& m) { std::fprintf(stderr, "report: %s\n", m.c_str()); };
  return o;
}

}  // namespace

int cmd_report(const Common& c, const std::string& run_dir) {
  if (!fs::exists(fs::path(run_dir) / "run.json")) {
    std::fprintf(stderr, "furrow report: %s: no run.json there: not a run folder (furrow run --out DIR makes one)\n", run_dir.c_str());
    return kUsage;
  }
  if (!load_nodes(c)) return kUsage;  // the cache's value types, for meshes' properties
  const fs::path page = report::write_report(run_dir, options_for(c));
  std::printf("%s\n", page.c_str());
  return kOk;
}

void write_run_page(const Common& c, const fs::path& run_dir) {
  try {
    const fs::path page = report::write_report(run_dir, options_for(c));
    std::fprintf(stderr, "run page: %s\n", page.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: the run page was not written: %s (the outputs are; `furrow report %s` tries again)\n", e.what(),
                 run_dir.c_str());
  }
}

}  // namespace furrow::cli
