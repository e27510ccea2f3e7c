#pragma once
// A graph file's sweep: (grid: axes multiply, each zip: group is one axis of
// paired values) expanded into its variants, each a list of assignments.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "graph/load/diagnostics.h"

namespace furrow {

struct Assignment {
  std::string name;  // var, or node.param
  YAML::Node value;
  SourceLoc loc;     // the value's file:line (sweep:), or "--set name=value"
};

// Every variant's assignments, in order (one empty variant without sweep:).
std::vector<std::vector<Assignment>> expand_sweep(const YAML::Node& root, const std::string& path, Diagnostics& d);

}  // namespace furrow
