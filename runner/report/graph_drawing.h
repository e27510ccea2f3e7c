#pragma once
// The run page's graph, laid out by Graphviz's dot as inline SVG (so its
// links work): graph.dot whole for a plan without includes; for one with
// includes (graph_views.json, graph/run/dot_views.h) the overview, each include
// a box, and below it a collapsible drawing per include, opened by
// clicking its box. Each drawing is cached in the page's folder under the
// checksum of its text: a rerun with the same plan and statuses lays
// nothing out again (dot takes 0.05-0.2 s a drawing).
#include <filesystem>
#include <functional>
#include <string>

namespace furrow::report {

// `assets`: the page's folder (its cached drawings); `warn`: what the page
// says went wrong (dot missing, a drawing dot could not lay out).
std::string graph_html(const std::filesystem::path& run_dir, const std::filesystem::path& assets,
                       const std::function<void(const std::string&)>& warn);

}  // namespace furrow::report
