#pragma once
// A graph as loaded from YAML and resolved for one sweep variant: vars
// substituted, includes flattened under their prefixes, params typed and
// defaulted against each node type's spec.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "graph/api/params.h"
#include "graph/load/diagnostics.h"

namespace furrow {

struct NodeType;

struct PortRef {
  std::string node, port;
  SourceLoc loc;
  bool reported = false;  // already an error (an include's interface lacks it): validation says no more
  std::string str() const { return node + "." + port; }
};

// What a node asks of a cluster's scheduler (`resources: {cpus: 2, mem: 4G,
// time: "1:00:00"}` in YAML; see the Slurm executor). Not part of the cache
// key: where and with how much a node runs does not change what it computes.
struct NodeResources {
  int cpus = 0;       // 0: the run's default
  std::string mem;    // Slurm's --mem: "4G", "500M"
  std::string time;   // Slurm's --time: "90", "1:00:00", "2-00:00:00"
};

struct NodeDef {
  std::string id;
  const NodeType* type = nullptr;
  std::string type_name;
  SourceLoc loc;                             // the node's id in the file
  Params params;                             // complete: defaults filled in
  std::map<std::string, SourceLoc> param_locs;
  std::map<std::string, PortRef> inputs;     // connected input ports
  std::vector<std::string> foreach_ports;    // empty: runs once
  NodeResources resources;
};

struct OutputDef {
  std::string name;      // export name (file stem unless `file` is given)
  PortRef from;
  std::string file;      // file name inside the run folder
  std::string metrics_prefix;
  SourceLoc loc;
};

struct Variant {
  std::string label;                                  // "" without a sweep
  std::vector<std::pair<std::string, std::string>> assignments;  // swept name -> value text
  std::map<std::string, NodeDef> nodes;
  std::vector<std::string> order;                     // node ids in file order
  std::vector<OutputDef> outputs;
  std::map<std::string, std::string> vars;            // resolved top-level vars (text)
  // References nothing consumes but that must resolve: included files'
  // interface entries and `export: false` outputs, with who wrote them.
  std::vector<std::pair<std::string, PortRef>> unconsumed_refs;
};

struct GraphDef {
  std::string file;          // as given
  std::string abs_file;      // absolute path
  std::string file_hash;     // content hash of the graph file and its includes
  std::vector<Variant> variants;
};

struct LoadOptions {
  // "name=value" (a var) or "node.param=value" (a node param), from --set.
  std::vector<std::string> sets;
};

// Loads, resolves and validates a graph file. Throws GraphError with every
// problem found (exit status 2 in the CLI).
GraphDef load_graph(const std::string& file, const LoadOptions& opts = {});

// Checks one resolved variant: edges, types, required inputs, cycles, then
// what each node's infer() can tell before anything runs (foreach lengths
// that disagree, map sizes a node cannot take).
void validate_variant(Variant& v, Diagnostics& diags);

// The variant's node ids, every node after the nodes it takes input from
// (each node's inputs in port order, depth first). The variant must have no
// cycle (validate_variant reports one). Walks with its own stack.
std::vector<std::string> upstream_first(const Variant& v);

// Output type of a node's port, taking `foreach` into account ("" if unknown).
std::string output_type(const NodeDef& n, const std::string& port);

}  // namespace furrow
