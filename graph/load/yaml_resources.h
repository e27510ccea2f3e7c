#pragma once
// A node's `resources:` (what it asks of a cluster's scheduler), read and
// checked where the file says it, so a typo fails `furrow validate` at its
// line instead of an sbatch call at submission:
//   resources: {cpus: 2, mem: 4G, time: "1:00:00"}
#include <yaml-cpp/yaml.h>

#include <string>

#include "graph/load/diagnostics.h"
#include "graph/load/graph_def.h"

namespace furrow {

// `raw` as written (for lines), `res` with vars substituted.
void read_node_resources(const std::string& file, const YAML::Node& raw, const YAML::Node& res, const std::string& node_id,
                         NodeResources& out, Diagnostics& d);

// Slurm's forms, checked without Slurm: a memory size ("4G", "500M", "2048")
// and a time limit ("90", "30:00", "1:00:00", "2-00", "2-12:00:00").
bool is_slurm_mem(const std::string& s);
bool is_slurm_time(const std::string& s);

}  // namespace furrow
