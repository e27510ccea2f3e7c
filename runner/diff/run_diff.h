#pragma once
// Two run folders compared from their records (run.json, metrics.json):
// what a researcher asks of two experiments. Which vars, --sets and graph
// differ; which nodes were given other params (changed there) and which
// only recompute because something above them changed (below a change);
// which outputs hold other values; the metrics side by side.
//
//   RunDiff d = diff_runs(read_run("A"), read_run("B"));
//   std::puts(format_diff(d, "A", "B").c_str());
//
// Plain C++ on nlohmann-json; no engine dependency.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace furrow {

struct RunRecord {
  nlohmann::json run;      // run.json
  nlohmann::json metrics;  // metrics.json (an empty object where there is none)
};

// Throws std::runtime_error naming the folder when it has no readable run.json.
RunRecord read_run(const std::filesystem::path& run_dir);

struct ValueChange {
  std::string name;
  std::optional<std::string> a, b;  // none: absent on that side
};

struct NodeChange {
  std::string id, type;
  std::vector<ValueChange> params;  // the params that differ (empty: only an input changed)
  bool below() const { return params.empty(); }
};

struct MetricChange {
  std::string name;
  std::optional<double> a, b;
  double change() const { return a && b ? *b - *a : 0; }
  // (b − a) / |a|; none where a is 0 or a side is missing.
  std::optional<double> relative() const;
};

struct RunDiff {
  std::optional<ValueChange> graph;       // the graph file or its contents' hash
  std::optional<ValueChange> version;     // furrow's version and git revision
  std::vector<ValueChange> vars;          // "label: name" for a sweep's variants, else the name
  std::vector<ValueChange> sets;          // the --set given to one run and not the other
  std::vector<NodeChange> nodes;          // key differs, in the plan's order
  std::vector<std::string> only_a, only_b;  // nodes in one plan only
  std::vector<std::string> outputs;       // outputs whose values differ (their keys)
  std::vector<MetricChange> metrics;      // every metric of either, in A's order then B's
  size_t same_nodes = 0;
  bool identical() const;                 // nothing above differs (metrics included)
};

RunDiff diff_runs(const RunRecord& a, const RunRecord& b);

// An output's name as run.json's outputs say it, "name@variant" in a sweep.
std::string output_name(const nlohmann::json& output);

// A text report: the causes first (graph, vars, sets, params), then the
// nodes below them, the outputs, and the metrics that changed (with
// `all_metrics`, every metric).
std::string format_diff(const RunDiff& d, const std::string& name_a, const std::string& name_b, bool all_metrics = false);

}  // namespace furrow
