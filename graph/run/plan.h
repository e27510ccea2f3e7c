#pragma once
// The executable plan: every node of every sweep variant with its cache key,
// computed before anything runs. Nodes with equal keys across variants are
// one plan node, so shared upstream work is done once.
#include <map>
#include <string>
#include <vector>

#include "graph/load/graph_def.h"
#include "graph/api/hash.h"

namespace furrow {

struct PlanInput {
  size_t node;       // plan index of the upstream node
  std::string port;  // its output port
  std::string from;  // "id.port" as written
};

struct PlanNode {
  std::string id;        // unique display id: the graph id, plus "@variant" where variants differ
  std::string graph_id;  // the id in the graph file
  const NodeDef* def = nullptr;
  Key key;
  std::map<std::string, Key> out_keys;
  std::map<std::string, PlanInput> inputs;
  std::vector<size_t> deps;  // distinct upstream plan nodes
  std::vector<std::string> variants;
  std::string recipe_id;     // where explain finds what this node was last computed from
  bool foreach() const { return !def->foreach_ports.empty(); }
};

struct PlanOutput {
  const OutputDef* def = nullptr;
  std::string variant;  // label, "" without a sweep
  size_t node = 0;
  std::string port;
};

struct Plan {
  const GraphDef* graph = nullptr;
  std::vector<PlanNode> nodes;  // topological order
  std::vector<PlanOutput> outputs;
};

Plan make_plan(const GraphDef& g);

// The key of one frame of a foreach node, and of one of that frame's outputs.
Key frame_key(const Key& node_key, size_t frame);
Key output_key(const Key& key, const std::string& port);

}  // namespace furrow
