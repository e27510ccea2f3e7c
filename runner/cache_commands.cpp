// furrow cache ls | du | gc --max-size S | clear | init --group G
#include <cstdio>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <map>

#include "graph/store/cache.h"
#include "graph/store/group_cache.h"
#include "runner/cli.h"

namespace furrow::cli {

namespace fs = std::filesystem;

namespace {
// What gc or clear did, and what it left for the live runs.
void print_sweep(const char* verb, const CacheSweep& s, const DiskCache& cache) {
  std::printf("%s %zu entries (%s) and %zu unused lock files in %s; %s left\n", verb, s.removed, format_size(s.removed_bytes).c_str(),
              s.locks_removed, cache.root().c_str(), format_size(cache.total_bytes()).c_str());
  if (s.kept == 0) return;
  std::printf("kept %zu entries (%s) that %zu live run(s) use:\n", s.kept, format_size(s.kept_bytes).c_str(), s.holders.size());
  for (const auto& h : s.holders) std::printf("  %s\n", h.c_str());
  std::printf("run the same command again once they have ended to take those too\n");
}
}  // namespace

int cmd_cache(const Common& c, const std::string& action, const std::string& max_size, const std::string& group) {
  if (action == "init") {
    if (group.empty()) {
      std::fprintf(stderr, "furrow: cache init needs --group (the Unix group whose members share the cache)\n");
      return kUsage;
    }
    const fs::path root = default_cache_root(c.cache);
    try {
      make_group_cache(root, group);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "furrow: cache init: %s\n", e.what());
      return kNodeFailed;
    }
    std::printf("%s is a cache of the group %s: its members run with --cache %s (or FURROW_CACHE=%s)\n", root.c_str(), group.c_str(),
                root.c_str(), root.c_str());
    return kOk;
  }
  if (!load_nodes(c)) return kUsage;  // plugin types may be needed to describe entries
  DiskCache cache(default_cache_root(c.cache));
  if (action == "ls") {
    auto entries = cache.list();
    std::sort(entries.begin(), entries.end(), [](auto& a, auto& b) { return a.last_used > b.last_used; });
    for (auto& e : entries)
      std::printf("%s  %10s  %-18s  %-16s  %s\n", e.key.empty() ? "?" : e.key.short_hex().c_str(),
                  format_size(e.bytes).c_str(), e.type.c_str(), e.node_type.c_str(), e.node_id.c_str());
    std::printf("%zu entries in %s\n", entries.size(), cache.root().c_str());
  } else if (action == "du") {
    std::map<std::string, std::pair<size_t, uint64_t>> by_type;
    uint64_t total = 0;
    auto entries = cache.list();
    for (auto& e : entries) {
      auto& t = by_type[e.node_type.empty() ? "(frames manifest)" : e.node_type];
      t.first++;
      t.second += e.bytes;
      total += e.bytes;
    }
    for (auto& [t, v] : by_type) std::printf("%-24s %6zu entries  %10s\n", t.c_str(), v.first, format_size(v.second).c_str());
    std::printf("total: %zu entries, %s in %s\n", entries.size(), format_size(total).c_str(), cache.root().c_str());
  } else if (action == "gc") {
    if (max_size.empty()) {
      std::fprintf(stderr, "furrow: cache gc needs --max-size (e.g. --max-size 10G)\n");
      return kUsage;
    }
    uint64_t max;
    try {
      max = parse_size(max_size);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "furrow: --max-size: %s\n", e.what());
      return kUsage;
    }
    print_sweep("removed", cache.gc(max), cache);
  } else if (action == "clear") {
    print_sweep("cleared", cache.clear(), cache);
  }
  return kOk;
}

}  // namespace furrow::cli
