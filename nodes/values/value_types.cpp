#include "nodes/values/value_types.h"

#include "graph/api/registry.h"

namespace furrow {

// Every shared object keeps its own registration list (registry.h): this one
// holds the value types defined in nodes/values/.
void register_domain_value_types(Registry& r) { register_this_module(r); }

}  // namespace furrow
