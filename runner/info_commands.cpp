// furrow nodes / describe.
#include <fmt/format.h>

#include <cstdio>

#include "graph/load/diagnostics.h"
#include "graph/api/plugin.h"
#include "graph/api/registry.h"
#include "runner/cli.h"

namespace furrow::cli {

int cmd_nodes(const Common& c) {
  if (!load_nodes(c)) return kUsage;
  auto nodes = Registry::global().nodes();
  size_t w = 4;
  for (auto* n : nodes) w = std::max(w, n->spec.type().size());
  for (auto* n : nodes) {
    std::string doc = n->spec.doc();
    if (auto dot = doc.find(". "); dot != std::string::npos) doc = doc.substr(0, dot + 1);
    std::string origin = n->origin == "builtin" ? "" : "  [" + n->origin + "]";
    std::printf("%-*s  %s%s\n", int(w), n->spec.type().c_str(), doc.c_str(), origin.c_str());
  }
  return kOk;
}

int cmd_describe(const Common& c, const std::string& type) {
  if (!load_nodes(c)) return kUsage;
  const NodeType* t = Registry::global().find_node(type);
  if (!t) {
    std::fprintf(stderr, "furrow: unknown node type '%s'%s\n", type.c_str(),
                 did_you_mean(type, Registry::global().node_type_names()).c_str());
    return kUsage;
  }
  const NodeSpec& s = t->spec;
  std::string out = fmt::format("{} (version {}){}\n  {}\n", s.type(), s.version(),
                                t->origin == "builtin" ? "" : " from " + t->origin, s.doc());
  out += "\ninputs:\n";
  if (s.inputs().empty() && !s.named_inputs()) out += "  (none)\n";
  for (auto& p : s.inputs())
    out += fmt::format("  {:<14} {:<18} {}{}{}\n", p.name, p.type, p.doc, p.optional ? " (optional)" : "",
                       p.holds_whole.empty() ? "" : " (held in memory whole: " + p.holds_whole + ")");
  if (auto& p = s.named_inputs()) out += fmt::format("  {:<14} {:<18} {} (any number, named in the graph)\n", p->name, p->type, p->doc);
  out += "\noutputs:\n";
  for (auto& p : s.outputs()) out += fmt::format("  {:<14} {:<18} {}\n", p.name, p.type, p.doc);
  out += "\nparams:\n";
  if (s.params().empty()) out += "  (none)\n";
  for (auto& p : s.params()) {
    std::string extra;
    if (p.default_value) extra += " default " + param_value_text(*p.default_value);
    else extra += " required";
    if (p.min || p.max)
      extra += fmt::format(", range [{}, {}]", p.min ? fmt::format("{}", *p.min) : "-inf", p.max ? fmt::format("{}", *p.max) : "inf");
    if (!p.choices.empty()) extra += fmt::format(", one of {}", fmt::join(p.choices, " | "));
    out += fmt::format("  {:<14} {:<12} {}  ({})\n", p.name, param_kind_name(p.kind), p.doc, extra.substr(1));
  }
  out += "\nWith `foreach: <input>` a node runs once per frame of a sequence on that input; its outputs become seq<T>.\n";
  std::fputs(out.c_str(), stdout);
  return kOk;
}

}  // namespace furrow::cli
