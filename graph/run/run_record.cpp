#include "graph/run/run_record.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <cctype>
#include <cstring>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "graph/build_info.h"
#include "graph/run/dot_views.h"
#include "graph/run/explain.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace furrow {

namespace {

// A sweep variant's folder: its label ("sigma=1.0,seed=2") with every
// character a path would read as structure replaced, so no swept value
// ("../x", "/etc") leads outside the run folder (an output's own `file:` is
// checked by the loader).
std::string variant_folder(const std::string& variant) {
  std::string out;
  for (char c : variant)
    out += (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("._=,+-@[]", c)) && c != '\0' ? c : '_';
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

}  // namespace

std::string furrow_version() { return FURROW_VERSION; }
std::string furrow_git_revision() { return FURROW_GIT_REVISION; }

namespace {

// A CSV cell: quoted (RFC 4180) when it holds a comma, quote or line break,
// as a variant's label "sigma=1.0,seed=2" does.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// sweep.csv and sweep.md: one row per variant (its label and swept values),
// one column per exported metric, named output.metric, so an ablation reads
// as one table.
void write_sweep_table(const GraphDef& g, const std::vector<std::string>& columns,
                       const std::map<std::string, std::map<std::string, double>>& cells, const fs::path& dir) {
  std::vector<std::string> swept;
  for (auto& v : g.variants)
    for (auto& [k, _] : v.assignments)
      if (std::find(swept.begin(), swept.end(), k) == swept.end()) swept.push_back(k);
  std::string csv = "variant", md = "| variant";
  for (auto& k : swept) csv += "," + k, md += " | " + k;
  for (auto& c : columns) csv += "," + c, md += " | " + c;
  csv += "\n", md += " |\n|---";
  for (size_t i = 0; i < swept.size() + columns.size(); ++i) md += "|---";
  md += "|\n";
  for (auto& v : g.variants) {
    std::map<std::string, std::string> assigned(v.assignments.begin(), v.assignments.end());
    csv += csv_field(v.label), md += "| " + v.label;
    for (auto& k : swept) csv += "," + csv_field(assigned[k]), md += " | " + assigned[k];
    auto row = cells.find(v.label);
    for (auto& c : columns) {
      std::string num, shown;
      if (row != cells.end())
        if (auto it = row->second.find(c); it != row->second.end()) num = fmt::format("{}", it->second), shown = fmt::format("{:.4g}", it->second);
      csv += "," + num, md += " | " + shown;
    }
    csv += "\n", md += " |\n";
  }
  write_file_atomic(dir / "sweep.csv", csv);
  write_file_atomic(dir / "sweep.md", md);
}

// What the exported metrics outputs gave: per name, each variant's value
// (metrics.json), and per variant the "output.metric" cells (the sweep table).
struct ExportedMetrics {
  struct Hit {
    std::string variant;
    double value;
  };
  std::map<std::string, std::vector<Hit>> by_name;
  std::vector<std::string> sweep_columns;
  std::map<std::string, std::map<std::string, double>> sweep_cells;

  void add(const PlanOutput& o, const Metrics& m) {
    for (auto& [name, value] : m.values) {
      by_name[o.def->metrics_prefix + name].push_back({o.variant, value});
      const std::string column = o.def->name + "." + name;
      if (std::find(sweep_columns.begin(), sweep_columns.end(), column) == sweep_columns.end()) sweep_columns.push_back(column);
      sweep_cells[o.variant][column] = value;
    }
  }
  // metrics.json: one flat object. A name that several variants produce gets
  // the variant label appended, so nothing is silently overwritten.
  json flat() const {
    json mj = json::object();
    for (auto& [name, hits] : by_name) {
      if (hits.size() == 1) mj[name] = hits[0].value;
      else
        for (auto& h : hits) mj[h.variant.empty() ? name : name + "@" + h.variant] = h.value;
    }
    return mj;
  }
};

// Exports one output (its files and NAME.provenance.json); returns its run.json record.
json export_output(const Plan& plan, Executor& ex, const RunInfo& info, const PlanOutput& o, ExportedMetrics& metrics,
                   Reporter& reporter, bool& ok) {
  const PlanNode& pn = plan.nodes[o.node];
  const auto status = ex.results()[o.node].status;
  json rec;
  rec["name"] = o.def->name;
  if (!o.variant.empty()) rec["variant"] = o.variant;
  rec["node"] = pn.id;
  rec["port"] = o.port;
  rec["key"] = pn.out_keys.at(o.port).hex();
  if (status != NodeStatus::Computed && status != NodeStatus::Cached) {
    rec["status"] = "not exported: node " + std::string(status_name(status));
    return rec;
  }
  fs::path base = info.out_dir;
  if (!o.variant.empty()) base /= variant_folder(o.variant);  // one folder per sweep variant
  base /= o.def->file;
  try {
    ValuePtr v = ex.get(o.node, o.port);
    json files = json::array();
    for (auto& f : v->export_to(base)) files.push_back(fs::relative(f, info.out_dir).string());
    rec["files"] = files;
    json prov;
    prov["output"] = o.def->name;
    prov["node"] = pn.id;
    prov["type"] = pn.def->type_name;
    prov["port"] = o.port;
    prov["key"] = rec["key"];
    prov["run"] = info.run_id;
    prov["graph"] = plan.graph->abs_file;
    if (!o.variant.empty()) prov["variant"] = o.variant;
    prov["files"] = files;
    write_file_atomic(fs::path(base.string() + ".provenance.json"), prov.dump(2) + "\n");
    if (auto m = value_cast<Metrics>(v)) metrics.add(o, *m);
  } catch (const std::exception& e) {
    ok = false;
    rec["status"] = std::string("export failed: ") + e.what();
    reporter.message(true, fmt::format("export of output '{}' failed: {}", o.def->name, e.what()));
  }
  return rec;
}

// run.json's record of every planned node: key, status, time, frames, params.
json node_records(const Plan& plan, Executor& ex, const RunInfo& info) {
  json nodes = json::array();
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const PlanNode& pn = plan.nodes[i];
    const NodeResult& r = ex.results()[i];
    json n;
    n["id"] = pn.id;
    n["type"] = pn.def->type_name;
    n["key"] = pn.key.hex();
    n["status"] = status_name(r.status);
    n["seconds"] = r.seconds;
    if (pn.foreach()) {
      n["frames"] = r.frames;
      n["frames_reused"] = r.frames_cached;
    }
    json params = json::object();
    for (auto& [name, v] : pn.def->params.all()) params[name] = param_value_text(v);
    n["params"] = params;
    if (!r.error.empty()) n["error"] = r.error;
    if (auto x = info.node_extras.find(pn.id); x != info.node_extras.end())
      for (auto& [k, v] : x->second.items()) n[k] = v;
    nodes.push_back(n);
  }
  return nodes;
}

// run.json's timeline: what each worker computed when (graph/run/timeline.h),
// a foreach node's back-to-back frames on one worker as one bar.
json timeline_records(const Plan& plan, const Executor& ex) {
  json bars = json::array();
  for (const TimelineBar& b : ex.timeline().bars()) {
    json j = {{"node", plan.nodes[b.node].id}, {"worker", b.worker}, {"start", b.start}, {"end", b.end}};
    if (b.frames) j["frames"] = {b.first_frame, b.last_frame, b.frame_count};
    bars.push_back(j);
  }
  return bars;
}

// Each node coloured by what this run did and linked to its row on the run
// page (index.html#node-ID).
std::vector<DotStyle> status_styles(const Plan& plan, const Executor& ex) {
  std::vector<DotStyle> styles;
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const NodeResult& r = ex.results()[i];
    const char* fill = r.status == NodeStatus::Computed ? "#f8c27a"
                       : r.status == NodeStatus::Cached ? "#b7e4a7"
                       : r.status == NodeStatus::Failed ? "#f28b82"
                       : r.status == NodeStatus::Skipped ? "#d5d5d5"
                                                        : "#ffffff";
    std::string tip = fmt::format("{}: {} ({:.3g} s)", plan.nodes[i].id, status_name(r.status), r.seconds);
    if (!r.error.empty()) tip += " " + r.error;
    styles.push_back({fill, tip, "#node-" + plan.nodes[i].id});
  }
  return styles;
}

json variant_records(const GraphDef& g) {
  json variants = json::array();
  for (auto& v : g.variants) {
    json vj;
    vj["label"] = v.label;
    json assigned = json::object();
    for (auto& [k, val] : v.assignments) assigned[k] = val;
    vj["assignments"] = assigned;
    vj["vars"] = v.vars;
    variants.push_back(vj);
  }
  return variants;
}

}  // namespace

MemoryUse memory_use(const Executor& ex) {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return {uint64_t(ru.ru_maxrss) * 1024, ex.memory().peak_bytes(), ex.memory().limit()};
}

bool export_and_record(const Plan& plan, Executor& ex, const RunInfo& info, Reporter& reporter) {
  fs::create_directories(info.out_dir);
  bool ok = true;
  json outputs = json::array();
  ExportedMetrics metrics;
  for (auto& o : plan.outputs) outputs.push_back(export_output(plan, ex, info, o, metrics, reporter, ok));
  if (!metrics.by_name.empty()) write_file_atomic(info.out_dir / "metrics.json", metrics.flat().dump(2) + "\n");
  if (plan.graph->variants.size() > 1 && !metrics.sweep_columns.empty())
    write_sweep_table(*plan.graph, metrics.sweep_columns, metrics.sweep_cells, info.out_dir);

  json run;
  run["furrow"] = {{"version", furrow_version()}, {"git", furrow_git_revision()}};
  run["graph"] = {{"file", plan.graph->abs_file}, {"hash", plan.graph->file_hash}};
  const std::string status = ex.interrupted() ? "interrupted" : ex.failed() || !ok ? "failed" : "ok";
  run["run"] = {{"id", info.run_id}, {"started", info.started}, {"seconds", info.seconds},
                {"jobs", info.jobs}, {"executor", info.executor}, {"status", status}, {"sets", info.sets}};
  // Entries found damaged this run, removed and recomputed (or left to the
  // next run where the run stopped first).
  json repairs = json::array();
  for (const CacheRepair& rep : ex.cache().repairs())
    repairs.push_back({{"key", rep.key.hex()}, {"node", rep.node_id}, {"why", rep.why}});
  run["cache_repairs"] = repairs;
  const MemoryUse mem = memory_use(ex);
  run["memory"] = {{"peak_rss_bytes", mem.peak_rss_bytes}, {"layer_peak_bytes", mem.layer_peak_bytes},
                   {"layer_limit_bytes", mem.layer_limit_bytes}};
  run["libraries"] = Registry::global().library_versions();
  run["variants"] = variant_records(*plan.graph);
  run["nodes"] = node_records(plan, ex, info);
  run["outputs"] = outputs;
  run["timeline"] = timeline_records(plan, ex);
  // graph.dot: the whole plan, what `furrow report` lays out for a small
  // graph; graph_views.json: the same drawn include by include (dot_views.h),
  // what the run page shows for a big one.
  const std::vector<DotStyle> styles = status_styles(plan, ex);
  write_file_atomic(info.out_dir / "graph.dot", to_dot(plan, styles));
  write_file_atomic(info.out_dir / "graph_views.json", json(include_views(plan, styles)).dump(1) + "\n");
  write_file_atomic(info.out_dir / "run.json", run.dump(2) + "\n");
  return ok;
}

}  // namespace furrow
