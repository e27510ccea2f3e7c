#include "graph/load/yaml_resources.h"

#include <fmt/format.h>

#include <regex>

#include "graph/load/yaml_params.h"

namespace furrow {

bool is_slurm_mem(const std::string& s) {
  static const std::regex re("[1-9][0-9]{0,11}[KMGT]?");
  return std::regex_match(s, re);
}

bool is_slurm_time(const std::string& s) {
  // minutes | minutes:seconds | hours:minutes:seconds | days-hours[:minutes[:seconds]]
  static const std::regex re("([0-9]{1,7}(:[0-5]?[0-9]){0,2})|([0-9]{1,4}-[0-9]{1,2}(:[0-5]?[0-9]){0,2})");
  return std::regex_match(s, re) && s.find_first_not_of("0:-") != std::string::npos;
}

void read_node_resources(const std::string& file, const YAML::Node& raw, const YAML::Node& res, const std::string& node_id,
                         NodeResources& out, Diagnostics& d) {
  // Where each value was written (vars substituted in `res` lose their marks).
  auto at = [&](const char* key) { return loc_of(file, raw.IsMap() && raw[key] ? raw[key] : raw); };
  const std::string who = fmt::format("node '{}': resources", node_id);
  if (!res.IsMap()) {
    d.error(loc_of(file, raw), who + ": must be a mapping, e.g. {cpus: 2, mem: 4G, time: \"1:00:00\"}");
    return;
  }
  check_keys(file, raw, {"cpus", "mem", "time"}, who, d);
  if (auto c = res["cpus"]) {
    int cpus = 0;
    if (!YAML::convert<int>::decode(c, cpus) || cpus < 1 || cpus > 1024)
      d.error(at("cpus"), fmt::format("{}: cpus is '{}', not a whole number from 1 to 1024", who, scalar_text(c)));
    else
      out.cpus = cpus;
  }
  if (auto m = res["mem"]) {
    if (!m.IsScalar() || !is_slurm_mem(m.Scalar()))
      d.error(at("mem"), fmt::format("{}: mem is '{}', not a size such as 500M or 4G", who, scalar_text(m)));
    else
      out.mem = m.Scalar();
  }
  if (auto t = res["time"]) {
    if (!t.IsScalar() || !is_slurm_time(t.Scalar()))
      d.error(at("time"), fmt::format("{}: time is '{}', not a limit such as 90 (minutes), 1:00:00 or 2-00:00:00", who,
                                           scalar_text(t)));
    else
      out.time = t.Scalar();
  }
}

}  // namespace furrow
