#include "graph/run/rank_task.h"

#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "base/io/atomic_file.h"

namespace furrow {

namespace {
using nlohmann::json;

// A param value with its kind, so that 3 (an int) and 3.0 (a float) come
// back as what they were.
json param_json(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          return {{"bool", x}};
        else if constexpr (std::is_same_v<T, int64_t>)
          return {{"int", x}};
        else if constexpr (std::is_same_v<T, double>)
          return {{"float", x}};
        else if constexpr (std::is_same_v<T, std::string>)
          return {{"string", x}};
        else if constexpr (std::is_same_v<T, std::vector<double>>)
          return {{"floats", x}};
        else
          return {{"strings", x}};
      },
      v);
}
ParamValue param_value(const json& j) {
  if (j.contains("bool")) return j["bool"].get<bool>();
  if (j.contains("int")) return j["int"].get<int64_t>();
  if (j.contains("float")) return j["float"].get<double>();
  if (j.contains("string")) return j["string"].get<std::string>();
  if (j.contains("floats")) return j["floats"].get<std::vector<double>>();
  if (j.contains("strings")) return j["strings"].get<std::vector<std::string>>();
  throw std::runtime_error("a param of no known kind: " + j.dump());
}
}  // namespace

void write_rank_task(const std::filesystem::path& file, const RankTask& t) {
  json j;
  j["format"] = 1;
  j["node_type"] = t.node_type, j["node_id"] = t.node_id, j["plan_id"] = t.plan_id;
  j["key"] = t.key.hex();
  j["seed"] = t.seed, j["jobs"] = t.jobs, j["ranks"] = t.ranks, j["across_machines"] = t.across_machines;
  j["cache"] = t.cache_root.string(), j["work_dir"] = t.work_dir.string(), j["rendezvous"] = t.rendezvous.string();
  for (auto& [port, k] : t.inputs) j["inputs"][port] = k.hex();
  j["params"] = json::object();
  for (auto& [name, v] : t.params.all()) j["params"][name] = param_json(v);
  write_file_atomic(file, j.dump(1) + "\n");
}

RankTask read_rank_task(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the rank task (was the node's work folder removed?)", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  try {
    const json j = json::parse(text.str());
    if (j.value("format", 0) != 1) throw std::runtime_error("an unknown format (written by another furrow?)");
    RankTask t;
    t.node_type = j.at("node_type"), t.node_id = j.at("node_id"), t.plan_id = j.at("plan_id");
    t.key = Key::from_hex(j.at("key").get<std::string>());
    t.seed = j.at("seed"), t.jobs = j.at("jobs"), t.ranks = j.at("ranks"), t.across_machines = j.value("across_machines", false);
    t.cache_root = j.at("cache").get<std::string>(), t.work_dir = j.at("work_dir").get<std::string>();
    t.rendezvous = j.at("rendezvous").get<std::string>();
    if (j.contains("inputs"))
      for (auto& [port, k] : j["inputs"].items()) t.inputs[port] = Key::from_hex(k.get<std::string>());
    for (auto& [name, v] : j.at("params").items()) t.params.set(name, param_value(v));
    return t;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a rank task: {}", file.string(), e.what()));
  }
}

}  // namespace furrow
