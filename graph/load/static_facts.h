#pragma once
// What can be known of a variant's values before anything runs (Node::infer
// over the graph, upstream first): sequence lengths and map sizes. Validate
// reports what cannot run from it; the Slurm executor sizes a foreach node's
// job array by the frame count it gives.
#include <map>
#include <optional>
#include <string>

#include "graph/load/diagnostics.h"
#include "graph/load/graph_def.h"
#include "graph/api/node.h"

namespace furrow {

struct VariantFacts {
  std::map<std::string, FactsByPort> outputs;       // node id -> output port -> facts
  std::map<std::string, size_t> foreach_frames;     // foreach node id -> its frame count, where known
};

// With `d`, a node's infer complaints and foreach inputs of known, different
// lengths are errors at the node's line; without, they are left out.
VariantFacts infer_static_facts(const Variant& v, Diagnostics* d);

}  // namespace furrow
