#include "nodes/builtin_module.h"

#include <fmt/format.h>

#include <OpenMesh/Core/System/config.h>
#include <opencv2/core/version.hpp>

#include "graph/registry.h"

namespace furrow {

// The geometry and image libraries the stages use (the engine uses neither).
FURROW_LIBRARY_VERSION("OpenMesh", fmt::format("{}.{}", OM_VERSION >> 16, (OM_VERSION >> 8) & 0xff));
FURROW_LIBRARY_VERSION("OpenCV", CV_VERSION);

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
