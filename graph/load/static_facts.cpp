#include "graph/load/static_facts.h"

#include <fmt/format.h>

namespace furrow {

VariantFacts infer_static_facts(const Variant& v, Diagnostics* d) {
  VariantFacts facts;
  for (const std::string& id : upstream_first(v)) {
    const NodeDef& n = v.nodes.at(id);
    if (!n.type) continue;
    FactsByPort in;
    for (auto& [port, ref] : n.inputs)
      if (auto f = facts.outputs.find(ref.node); f != facts.outputs.end())
        if (auto p = f->second.find(ref.port); p != f->second.end()) in[port] = p->second;
    std::optional<size_t> frames;
    std::string first_port;
    bool agree = true;
    for (auto& port : n.foreach_ports) {
      auto it = in.find(port);
      if (it == in.end()) continue;
      if (it->second.frames) {
        if (frames && *frames != *it->second.frames) {
          if (d)
            d->error(n.loc, fmt::format("node '{}': foreach inputs disagree in length: '{}' has {} frames, '{}' has {}", id,
                                        first_port, *frames, port, *it->second.frames));
          agree = false;
        }
        if (!frames) frames = it->second.frames, first_port = port;
      }
      it->second.frames.reset();  // the node sees one frame
    }
    FactsByPort out;
    try {
      n.type->make()->infer(n.params, in, out);
    } catch (const std::exception& e) {  // std::invalid_argument by contract; anything else is said the same way
      if (d) d->error(n.loc, fmt::format("node '{}' ({}): {}", id, n.type_name, e.what()));
    }
    if (!n.foreach_ports.empty()) {
      for (auto& [_, f] : out) f.frames = agree ? frames : std::nullopt;
      if (agree && frames) facts.foreach_frames[id] = *frames;
    }
    facts.outputs[id] = std::move(out);
  }
  return facts;
}

}  // namespace furrow
