#include "graph/load/yaml_sweep.h"

#include <fmt/format.h>

#include "graph/load/yaml_params.h"

namespace furrow {

std::vector<std::vector<Assignment>> expand_sweep(const YAML::Node& root, const std::string& path, Diagnostics& d) {
  auto sweep = root["sweep"];
  std::vector<std::vector<std::vector<Assignment>>> axes;  // axis -> choice -> assignments
  if (!sweep) return {{}};
  if (!sweep.IsMap()) { d.error(loc_of(path, sweep), "sweep: must have grid: and/or zip:"); return {{}}; }
  check_keys(path, sweep, {"grid", "zip"}, "sweep", d);
  if (auto grid = sweep["grid"]) {
    if (!grid.IsMap()) d.error(loc_of(path, grid), "sweep.grid: must map a name to a list of values");
    else
      for (auto kv : grid) {
        if (!kv.second.IsSequence() || kv.second.size() == 0) {
          d.error(loc_of(path, kv.second), fmt::format("sweep.grid.{}: needs a non-empty list", kv.first.Scalar()));
          continue;
        }
        std::vector<std::vector<Assignment>> axis;
        for (auto v : kv.second) axis.push_back({{kv.first.Scalar(), v, loc_of(path, v)}});
        axes.push_back(axis);
      }
  }
  if (auto zip = sweep["zip"]) {
    std::vector<YAML::Node> groups;
    if (zip.IsMap()) groups.push_back(zip);
    else if (zip.IsSequence()) for (auto g : zip) groups.push_back(g);
    for (auto& g : groups) {
      if (!g.IsMap()) { d.error(loc_of(path, g), "sweep.zip: each group maps names to equal-length lists"); continue; }
      size_t n = 0;
      bool ok = true;
      for (auto kv : g) {
        if (!kv.second.IsSequence()) { ok = false; d.error(loc_of(path, kv.second), "sweep.zip: values must be lists"); continue; }
        if (n && kv.second.size() != n) {
          ok = false;
          d.error(loc_of(path, kv.second), fmt::format("sweep.zip: '{}' has {} values, the group has {}", kv.first.Scalar(), kv.second.size(), n));
        }
        n = std::max(n, size_t(kv.second.size()));
      }
      if (!ok || n == 0) continue;
      std::vector<std::vector<Assignment>> axis(n);
      for (auto kv : g)
        for (size_t i = 0; i < n; ++i) axis[i].push_back({kv.first.Scalar(), kv.second[i], loc_of(path, kv.second[i])});
      axes.push_back(axis);
    }
  }
  std::vector<std::vector<Assignment>> variants{{}};
  for (auto& axis : axes) {
    std::vector<std::vector<Assignment>> next;
    for (auto& v : variants)
      for (auto& choice : axis) {
        auto w = v;
        w.insert(w.end(), choice.begin(), choice.end());
        next.push_back(w);
      }
    variants = std::move(next);
  }
  return variants;
}

}  // namespace furrow
