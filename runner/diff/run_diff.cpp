#include "runner/diff/run_diff.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace furrow {

namespace {

using json = nlohmann::json;

json read_json_file(const std::filesystem::path& f) {
  std::ifstream in(f);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be read", f.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

std::string text_of(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// Name -> value of a JSON object, in its order, as text.
std::vector<std::pair<std::string, std::string>> entries(const json& o) {
  std::vector<std::pair<std::string, std::string>> out;
  if (o.is_object())
    for (auto& [k, v] : o.items()) out.emplace_back(k, text_of(v));
  return out;
}

// The values of two name -> value lists that differ, A's names first.
std::vector<ValueChange> changes(const std::vector<std::pair<std::string, std::string>>& a,
                                 const std::vector<std::pair<std::string, std::string>>& b, const std::string& prefix = "") {
  std::map<std::string, std::string> in_b(b.begin(), b.end()), in_a(a.begin(), a.end());
  std::vector<ValueChange> out;
  for (auto& [k, v] : a) {
    auto it = in_b.find(k);
    if (it == in_b.end()) out.push_back({prefix + k, v, std::nullopt});
    else if (it->second != v) out.push_back({prefix + k, v, it->second});
  }
  for (auto& [k, v] : b)
    if (!in_a.count(k)) out.push_back({prefix + k, std::nullopt, v});
  return out;
}

// j[key] where it is an array, else an empty one: a reference into `j`, so
// pointers to its elements stay valid (json::value() returns a copy).
const json& array_at(const json& j, const char* key) {
  static const json empty = json::array();
  return j.is_object() && j.contains(key) && j[key].is_array() ? j[key] : empty;
}

std::string shown(const std::optional<std::string>& v) { return v ? *v : "(none)"; }

std::string number(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

RunRecord read_run(const std::filesystem::path& dir) {
  const auto run = dir / "run.json";
  if (!std::filesystem::exists(run))
    throw std::runtime_error(fmt::format("{}: no run.json there: not a run folder (furrow run --out DIR makes one)", dir.string()));
  RunRecord r;
  try {
    r.run = read_json_file(run);
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not readable JSON: {}", run.string(), e.what()));
  }
  r.metrics = std::filesystem::exists(dir / "metrics.json") ? read_json_file(dir / "metrics.json") : json::object();
  return r;
}

std::string output_name(const json& o) { return o.value("name", "") + (o.contains("variant") ? "@" + text_of(o["variant"]) : ""); }

std::optional<double> MetricChange::relative() const {
  if (!a || !b || *a == 0) return std::nullopt;
  return (*b - *a) / std::abs(*a);
}

bool RunDiff::identical() const {
  if (graph || version || !vars.empty() || !sets.empty() || !nodes.empty() || !only_a.empty() || !only_b.empty() || !outputs.empty())
    return false;
  for (const MetricChange& m : metrics)
    if (m.a != m.b) return false;
  return true;
}

namespace {

// The graph file or its contents, and the furrow that ran it.
void diff_graph_and_version(const json& a, const json& b, RunDiff& d) {
  const std::string ga = a["graph"].value("file", ""), gb = b["graph"].value("file", "");
  const std::string ha = a["graph"].value("hash", ""), hb = b["graph"].value("hash", "");
  if (ga != gb) d.graph = ValueChange{"graph", ga, gb};
  else if (ha != hb) d.graph = ValueChange{"graph contents (hash)", ha, hb};
  const std::string va = a["furrow"].value("version", "") + " " + a["furrow"].value("git", ""),
                    vb = b["furrow"].value("version", "") + " " + b["furrow"].value("git", "");
  if (va != vb) d.version = ValueChange{"furrow", va, vb};
}

// Vars, per variant label (a sweep's variants are matched by their
// labels); a change every variant shares is said once, without a label.
void diff_vars(const json& a, const json& b, RunDiff& d) {
  std::map<std::string, json> variants_b;
  for (const json& v : array_at(b, "variants")) variants_b[v.value("label", "")] = v;
  std::set<std::string> labels_a;
  std::vector<std::pair<std::string, ValueChange>> per_variant;  // (label, change)
  size_t matched = 0;
  for (const json& v : array_at(a, "variants")) {
    const std::string label = v.value("label", "");
    labels_a.insert(label);
    const auto it = variants_b.find(label);
    if (it == variants_b.end()) {
      d.vars.push_back({label + ": (variant)", label, std::nullopt});
      continue;
    }
    ++matched;
    for (ValueChange& c : changes(entries(v.value("vars", json::object())), entries(it->second.value("vars", json::object()))))
      per_variant.emplace_back(label, c);
  }
  auto same_change = [](const ValueChange& x, const ValueChange& y) { return x.name == y.name && x.a == y.a && x.b == y.b; };
  for (size_t i = 0; i < per_variant.size(); ++i) {
    const ValueChange& c = per_variant[i].second;
    size_t everywhere = 0, first = i;
    for (size_t j = 0; j < per_variant.size(); ++j)
      if (same_change(per_variant[j].second, c)) {
        ++everywhere;
        first = std::min(first, j);
      }
    if (everywhere == matched) {
      if (first == i) d.vars.push_back(c);
    } else {
      d.vars.push_back({(per_variant[i].first.empty() ? "" : per_variant[i].first + ": ") + c.name, c.a, c.b});
    }
  }
  for (auto& [label, v] : variants_b)
    if (!labels_a.count(label)) d.vars.push_back({label + ": (variant)", std::nullopt, label});
}

// Nodes by id: the same key, other params (or type), or in one run only.
void diff_nodes(const json& a, const json& b, RunDiff& d) {
  std::map<std::string, const json*> nodes_b;
  for (const json& n : array_at(b, "nodes")) nodes_b[n.value("id", "")] = &n;
  std::set<std::string> ids_a;
  for (const json& n : array_at(a, "nodes")) {
    const std::string id = n.value("id", "");
    ids_a.insert(id);
    const auto it = nodes_b.find(id);
    if (it == nodes_b.end()) {
      d.only_a.push_back(id);
      continue;
    }
    const json& m = *it->second;
    if (n.value("key", "") == m.value("key", "")) {
      ++d.same_nodes;
      continue;
    }
    NodeChange c{id, n.value("type", ""), changes(entries(n.value("params", json::object())), entries(m.value("params", json::object())))};
    if (n.value("type", "") != m.value("type", "")) c.params.insert(c.params.begin(), {"(type)", n.value("type", ""), m.value("type", "")});
    d.nodes.push_back(std::move(c));
  }
  for (const json& n : array_at(b, "nodes"))
    if (!ids_a.count(n.value("id", ""))) d.only_b.push_back(n.value("id", ""));
}

// Outputs whose values differ, and every metric side by side.
void diff_outputs_and_metrics(const RunRecord& A, const RunRecord& B, RunDiff& d) {
  std::map<std::string, std::string> out_b;
  for (const json& o : array_at(B.run, "outputs")) out_b[output_name(o)] = o.value("key", "");
  for (const json& o : array_at(A.run, "outputs")) {
    const std::string name = output_name(o);
    const auto it = out_b.find(name);
    if (it == out_b.end() || it->second != o.value("key", "")) d.outputs.push_back(name);
  }
  std::set<std::string> seen;
  auto value = [](const json& m, const std::string& k) -> std::optional<double> {
    if (!m.contains(k) || !m[k].is_number()) return std::nullopt;
    return m[k].get<double>();
  };
  for (const json* m : {&A.metrics, &B.metrics})
    for (auto& [k, v] : m->items())
      if (seen.insert(k).second) d.metrics.push_back({k, value(A.metrics, k), value(B.metrics, k)});
}

}  // namespace

RunDiff diff_runs(const RunRecord& A, const RunRecord& B) {
  const json &a = A.run, &b = B.run;
  RunDiff d;
  diff_graph_and_version(a, b, d);
  diff_vars(a, b, d);
  // --set: the ones one run was given and the other was not.
  std::vector<std::pair<std::string, std::string>> sa, sb;
  for (const json& s : array_at(a["run"], "sets")) sa.emplace_back(text_of(s), "given");
  for (const json& s : array_at(b["run"], "sets")) sb.emplace_back(text_of(s), "given");
  d.sets = changes(sa, sb);
  diff_nodes(a, b, d);
  diff_outputs_and_metrics(A, B, d);
  return d;
}

std::string format_diff(const RunDiff& d, const std::string& na, const std::string& nb, bool all_metrics) {
  std::string s = fmt::format("furrow diff {} {}\n", na, nb);
  if (d.identical()) return s + "the runs are the same: same graph, vars, params and values\n";
  auto line = [&](const ValueChange& c) { s += fmt::format("  {}: {} -> {}\n", c.name, shown(c.a), shown(c.b)); };
  if (d.graph) s += "graph:\n", line(*d.graph);
  if (d.version) s += "furrow:\n", line(*d.version);
  if (!d.vars.empty()) {
    s += "vars:\n";
    for (const auto& c : d.vars) line(c);
  }
  if (!d.sets.empty()) {
    s += "--set:\n";
    for (const auto& c : d.sets) s += fmt::format("  {}: only in {}\n", c.name, c.a ? na : nb);
  }
  size_t changed_here = 0, below = 0;
  for (const NodeChange& n : d.nodes) n.below() ? ++below : ++changed_here;
  if (changed_here) {
    s += fmt::format("nodes given other params ({}):\n", changed_here);
    for (const NodeChange& n : d.nodes)
      if (!n.below())
        for (const ValueChange& p : n.params) s += fmt::format("  {} ({}).{}: {} -> {}\n", n.id, n.type, p.name, shown(p.a), shown(p.b));
  }
  if (below) {
    s += fmt::format("nodes below a change (an input differs; {}):\n", below);
    for (const NodeChange& n : d.nodes)
      if (n.below()) s += fmt::format("  {} ({})\n", n.id, n.type);
  }
  for (const auto& [list, side] : {std::pair{&d.only_a, na}, std::pair{&d.only_b, nb}})
    if (!list->empty()) {
      s += fmt::format("nodes only in {} ({}):\n", side, list->size());
      for (const std::string& id : *list) s += "  " + id + "\n";
    }
  s += fmt::format("{} node(s) the same in both\n", d.same_nodes);
  if (!d.outputs.empty()) {
    s += fmt::format("outputs that differ ({}):", d.outputs.size());
    for (const std::string& o : d.outputs) s += " " + o;
    s += "\n";
  }
  size_t shown_metrics = 0;
  std::string table;
  for (const MetricChange& m : d.metrics) {
    if (!all_metrics && m.a == m.b) continue;
    ++shown_metrics;
    const auto rel = m.relative();
    table += fmt::format("  {:<44} {:>14} {:>14} {:>14} {:>9}\n", m.name, m.a ? number(*m.a) : "-", m.b ? number(*m.b) : "-",
                         m.a && m.b ? number(m.change()) : "", rel ? fmt::format("{:+.1f}%", 100 * *rel) : "");
  }
  if (shown_metrics)
    s += fmt::format("metrics{} ({}):\n  {:<44} {:>14} {:>14} {:>14} {:>9}\n", all_metrics ? "" : " that changed", shown_metrics, "name", na, nb,
                     "change", "relative") + table;
  else
    s += "metrics: the same\n";
  return s;
}

}  // namespace furrow
