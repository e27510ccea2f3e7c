#pragma once
// `furrow explain` and `furrow dot`: per node, whether a run would use the
// cache or recompute, and why (which param, version or input changed),
// by comparing the plan with the recipe recorded when the node last ran.
#include <string>
#include <vector>

#include "graph/cache.h"
#include "graph/plan.h"

namespace furrow {

struct Explanation {
  bool cached = false;
  std::string reason;
};

std::vector<Explanation> explain(const Plan& plan, const DiskCache& cache);

// Graphviz text; nodes coloured green (cached) or orange (would compute).
std::string to_dot(const Plan& plan, const std::vector<Explanation>& ex);

}  // namespace furrow
