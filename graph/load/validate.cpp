// Static checks of a resolved graph, before any compute: every edge names a
// real node and port, types match, required inputs are connected, foreach
// ports are sequence inputs, and there is no cycle.
#include <fmt/format.h>

#include <set>
#include <stdexcept>


#include "graph/load/graph_def.h"
#include "graph/api/registry.h"
#include "graph/load/static_facts.h"

namespace furrow {

namespace {
std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> out;
  for (auto& p : ports) out.push_back(p.name);
  return out;
}

// Resolves "node" (no port) to the node's only output; checks node and port exist.
bool check_ref(Variant& v, PortRef& ref, const std::string& who, Diagnostics& d) {
  if (ref.reported) return false;
  auto it = v.nodes.find(ref.node);
  if (it == v.nodes.end()) {
    d.error(ref.loc, fmt::format("{}: no node '{}'{}", who, ref.node, did_you_mean(ref.node, v.order)));
    return false;
  }
  const NodeDef& src = it->second;
  if (!src.type) return false;  // already reported as unknown type
  const auto& outs = src.type->spec.outputs();
  if (ref.port.empty()) {
    if (outs.size() == 1) ref.port = outs[0].name;
    else {
      d.error(ref.loc, fmt::format("{}: node '{}' has {} outputs; name one as {}.<port> ({})", who, ref.node, outs.size(),
                                   ref.node, fmt::join(port_names(outs), ", ")));
      return false;
    }
  }
  if (!src.type->spec.find_output(ref.port)) {
    d.error(ref.loc, fmt::format("{}: node '{}' ({}) has no output '{}'{}", who, ref.node, src.type_name, ref.port,
                                 did_you_mean(ref.port, port_names(outs))));
    return false;
  }
  return true;
}
}  // namespace

std::vector<std::string> upstream_first(const Variant& v) {
  std::vector<std::string> order;
  std::set<std::string> placed;
  for (auto& root : v.order) {
    std::vector<std::string> todo{root};
    while (!todo.empty()) {
      const std::string id = todo.back();
      if (placed.count(id) || !v.nodes.count(id)) { todo.pop_back(); continue; }
      bool ready = true;
      const auto& inputs = v.nodes.at(id).inputs;
      for (auto it = inputs.rbegin(); it != inputs.rend(); ++it)  // reversed: the first port is taken first
        if (v.nodes.count(it->second.node) && !placed.count(it->second.node)) { todo.push_back(it->second.node); ready = false; }
      if (ready) {
        placed.insert(id);
        order.push_back(id);
        todo.pop_back();
      }
    }
  }
  return order;
}

// An interface entry may name a node with several outputs (reached as
// include.entry.port); a port must exist. (One that names an include whole
// is refused as it is read.)
static void check_unconsumed(Variant& v, Diagnostics& d) {
  for (auto& [who, r] : v.unconsumed_refs) {
    PortRef ref = r;
    if (ref.reported) continue;
    if (ref.port.empty()) {
      if (!v.nodes.count(ref.node))
        d.error(ref.loc, fmt::format("{}: no node or include '{}'{}", who, ref.node, did_you_mean(ref.node, v.order)));
      continue;
    }
    check_ref(v, ref, who, d);
  }
}

void validate_variant(Variant& v, Diagnostics& d) {
  check_unconsumed(v, d);
  for (auto& id : v.order) {
    NodeDef& n = v.nodes.at(id);
    if (!n.type) continue;
    const NodeSpec& spec = n.type->spec;
    for (auto& fp : n.foreach_ports) {
      auto loc = n.param_locs.count("foreach:" + fp) ? n.param_locs.at("foreach:" + fp) : n.loc;
      if (!spec.find_input(fp))
        d.error(loc, fmt::format("node '{}': foreach names no input '{}'{}", id, fp, did_you_mean(fp, port_names(spec.inputs()))));
      else if (!n.inputs.count(fp))
        d.error(loc, fmt::format("node '{}': foreach input '{}' is not connected", id, fp));
    }
    for (auto& [port, ref] : n.inputs) {
      const PortSpec* in = spec.find_input(port);
      if (!in) {
        d.error(ref.loc, fmt::format("node '{}' ({}): no input port '{}'{}", id, spec.type(), port,
                                     did_you_mean(port, port_names(spec.inputs()))));
        continue;
      }
      if (!check_ref(v, ref, fmt::format("node '{}' input '{}'", id, port), d)) continue;
      std::string got = output_type(v.nodes.at(ref.node), ref.port);
      bool per_frame = std::find(n.foreach_ports.begin(), n.foreach_ports.end(), port) != n.foreach_ports.end();
      std::string want = per_frame ? seq_type(in->type) : in->type;
      if (!type_accepts(want, got))
        d.error(ref.loc, fmt::format("node '{}' input '{}' expects {}, but {} gives {}{}", id, port, want, ref.str(), got,
                                     per_frame ? " (foreach inputs take a sequence)" : ""));
    }
    for (auto& in : spec.inputs())
      if (!in.optional && !n.inputs.count(in.name))
        d.error(n.loc, fmt::format("node '{}' ({}): required input '{}' ({}) is not connected", id, spec.type(), in.name, in.type));
  }
  for (auto& o : v.outputs) check_ref(v, o.from, fmt::format("output '{}'", o.name), d);

  // Cycle detection by depth-first search; prints the cycle. The walk keeps
  // its own stack: a chain of tens of thousands of nodes (a generated graph)
  // would overflow the thread's stack as recursion.
  std::map<std::string, int> state;  // 0 new, 1 on the path, 2 done
  struct Step {
    std::string id;
    std::map<std::string, PortRef>::const_iterator next, end;
  };
  std::vector<Step> path;
  auto enter = [&](const std::string& id) {
    state[id] = 1;
    const auto& inputs = v.nodes.at(id).inputs;
    path.push_back(Step{id, inputs.begin(), inputs.end()});
  };
  for (auto& root : v.order) {
    if (state[root] != 0) continue;
    enter(root);
    while (!path.empty()) {
      Step& top = path.back();
      if (top.next == top.end) {
        state[top.id] = 2;
        path.pop_back();
        continue;
      }
      const PortRef& ref = (top.next++)->second;
      if (!v.nodes.count(ref.node)) continue;
      if (state[ref.node] == 1) {
        std::vector<std::string> cyc;
        for (auto it = path.rbegin(); it != path.rend(); ++it) {  // data flows upstream -> downstream
          cyc.push_back(it->id);
          if (it->id == ref.node) break;
        }
        d.error(v.nodes.at(ref.node).loc, fmt::format("cycle: {} -> {}", fmt::join(cyc, " -> "), cyc.front()));
      } else if (state[ref.node] == 0) {
        enter(ref.node);  // invalidates `top`
      }
    }
  }
  // Facts flow along edges that are all sound; on a broken graph (here or
  // in what the loader found before: an unknown type, a bad param) they
  // would only add noise to the errors already found.
  if (d.ok()) infer_static_facts(v, &d);
}

}  // namespace furrow
