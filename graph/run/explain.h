#pragma once
// `furrow explain` and `furrow dot`: per node, whether a run would use the
// cache or recompute, and why (which param, version or input changed),
// by comparing the plan with the recipe recorded when the node last ran.
#include <string>
#include <vector>

#include "graph/store/cache.h"
#include "graph/run/plan.h"

namespace furrow {

struct Explanation {
  bool cached = false;
  std::string reason;
};

std::vector<Explanation> explain(const Plan& plan, const DiskCache& cache);

// How one node is drawn: fill colour, tooltip and, where given, a link
// (an SVG made from the text keeps it: the run page links nodes to their row).
struct DotStyle {
  std::string fill, tooltip, url;
};

// `s` as a Graphviz string: quoted, its quotes and backslashes escaped, a
// line break as dot's \n.
std::string dot_quoted(const std::string& s);
// How every drawing of a plan opens: left to right, rounded filled boxes.
extern const char* const kDotPreamble;

// Graphviz text, left to right, one box per plan node, edges labelled by port.
std::string to_dot(const Plan& plan, const std::vector<DotStyle>& styles);
// Nodes coloured green (cached) or orange (would compute).
std::string to_dot(const Plan& plan, const std::vector<Explanation>& ex);

}  // namespace furrow
