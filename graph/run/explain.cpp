#include "graph/run/explain.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "graph/api/registry.h"

namespace furrow {

std::vector<Explanation> explain(const Plan& plan, const DiskCache& cache) {
  std::vector<Explanation> out(plan.nodes.size());
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const PlanNode& pn = plan.nodes[i];
    Explanation& e = out[i];
    bool all = true;
    for (auto& [_, k] : pn.out_keys) all = all && cache.contains(k);
    if (all) {
      e.cached = true;
      e.reason = "outputs are in the cache";
      continue;
    }
    std::ifstream in(cache.recipe_path(pn.recipe_id));
    nlohmann::json r;
    if (!in || !(in >> r)) {
      e.reason = "never computed with this cache";
      continue;
    }
    std::vector<std::string> why;
    if (r.value("key", "") == pn.key.hex()) {
      e.reason = "same inputs and params as last time, but the cache entry is gone (cleared, gc'd or corrupt)";
      continue;
    }
    if (r.value("type", "") != pn.def->type_name) why.push_back(fmt::format("type changed from {}", r.value("type", "")));
    if (r.value("version", "") != pn.def->type->spec.version())
      why.push_back(fmt::format("node version {} -> {}", r.value("version", ""), pn.def->type->spec.version()));
    auto old_params = r.value("params", nlohmann::json::object());
    for (auto& [name, v] : pn.def->params.all()) {
      std::string now = param_value_text(v);
      if (!old_params.contains(name)) why.push_back(fmt::format("new param {}={}", name, now));
      else if (old_params[name].get<std::string>() != now)
        why.push_back(fmt::format("param {} changed: {} -> {}", name, old_params[name].get<std::string>(), now));
    }
    auto old_inputs = r.value("inputs", nlohmann::json::object());
    for (auto& [port, inp] : pn.inputs) {
      std::string key = plan.nodes[inp.node].out_keys.at(inp.port).hex();
      if (!old_inputs.contains(port)) why.push_back(fmt::format("input '{}' newly connected to {}", port, inp.from));
      else if (old_inputs[port].value("key", "") != key) {
        std::string up = out[inp.node].cached ? "" : fmt::format(": '{}' recomputes", plan.nodes[inp.node].id);
        why.push_back(fmt::format("input '{}' changed (from {}){}", port, inp.from, up));
      }
    }
    for (auto& [port, _] : old_inputs.items())
      if (!pn.inputs.count(port)) why.push_back(fmt::format("input '{}' disconnected", port));
    if (why.empty()) why.push_back("its key changed (a file it reads, or what the node hashes, changed)");
    e.reason = fmt::format("{}", fmt::join(why, "; "));
  }
  return out;
}

const char* const kDotPreamble = "digraph furrow {\n  rankdir=LR;\n  node [shape=box, style=\"rounded,filled\", fontname=\"Helvetica\"];\n";

std::string dot_quoted(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : c == '\n' ? std::string("\\n") : std::string(1, c);
  return "\"" + o + "\"";
}

std::string to_dot(const Plan& plan, const std::vector<DotStyle>& styles) {
  std::string out = kDotPreamble;
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    // A real line break, which dot_quoted() writes as dot's \n (escaping a literal
    // backslash-n instead showed "\n" in the box).
    std::string label = n.id + "\n" + n.def->type_name + (n.foreach() ? " (foreach)" : "");
    out += fmt::format("  {} [label={}, fillcolor={}, tooltip={}{}];\n", dot_quoted(n.id), dot_quoted(label), dot_quoted(styles[i].fill),
                       dot_quoted(styles[i].tooltip), styles[i].url.empty() ? "" : ", URL=" + dot_quoted(styles[i].url));
  }
  for (auto& n : plan.nodes)
    for (auto& [port, in] : n.inputs)
      out += fmt::format("  {} -> {} [label={}];\n", dot_quoted(plan.nodes[in.node].id), dot_quoted(n.id), dot_quoted(in.port + " -> " + port));
  out += "}\n";
  return out;
}

std::string to_dot(const Plan& plan, const std::vector<Explanation>& ex) {
  std::vector<DotStyle> styles;
  for (auto& e : ex) styles.push_back({e.cached ? "#b7e4a7" : "#f8c27a", e.reason, ""});
  return to_dot(plan, styles);
}

}  // namespace furrow
