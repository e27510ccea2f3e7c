#pragma once
// Graph-file values as typed params: a YAML value converted to the kind a
// ParamSpec says (bool, int, float, string, choice, path, lists), checked
// against its range and choices; helpers the loader's files share.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "graph/load/diagnostics.h"
#include "graph/api/params.h"

namespace furrow {

// The node's position in its file (line and column from 1; 0 when unknown).
SourceLoc loc_of(const std::string& file, const YAML::Node& n);

// Every key of mapping `map` that is not in `allowed`: an error at the key,
// "<what>: unknown key 'k' (did you mean 'x'?)", what being e.g. "node 'a'".
void check_keys(const std::string& file, const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& what,
                Diagnostics& d);

// A scalar's text, or a sequence or map in YAML flow style, for messages and vars.
std::string scalar_text(const YAML::Node& n);

// `n` as param `p` of `who` (e.g. "node 'a'", "defaults: map.noise"); on a
// mismatch, an error at `at` and nothing. A relative path is made absolute
// against the folder of the file that wrote it (at.file).
std::optional<ParamValue> param_from_yaml(const ParamSpec& p, const YAML::Node& n, const SourceLoc& at, const std::string& who,
                                          Diagnostics& d);

// Every mapping in `root` that gives a key twice: an error at the second,
// naming the first's line (YAML keys are unique; yaml-cpp keeps both and
// finds the first, so the second would be silently ignored or, where a
// mapping is iterated, taken as well).
void check_duplicate_keys(const std::string& file, const YAML::Node& root, Diagnostics& d);

}  // namespace furrow
