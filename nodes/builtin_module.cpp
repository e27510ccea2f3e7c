#include "nodes/builtin_module.h"

#include "graph/registry.h"

namespace furrow {

void register_builtin_nodes(Registry& r) { register_this_module(r); }

Registry& builtin_registry() {
  static Registry& r = [] () -> Registry& {
    auto& g = Registry::global();
    register_builtin_nodes(g);
    return g;
  }();
  return r;
}

}  // namespace furrow
