#include "graph/run/rank_worker.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unistd.h>

#include "base/io/atomic_file.h"
#include "base/io/this_process.h"
#include "graph/api/registry.h"
#include "graph/store/cache.h"

namespace furrow {

namespace {
// What a rank's node sees: the task's params and inputs; outputs dropped.
class RankContext final : public ComputeContext, public Progress, public Logger {
 public:
  RankContext(const RankTask& t, int rank, std::map<std::string, ValuePtr> inputs, const std::function<void(const std::string&)>& log)
      : t_(t), rank_(rank), inputs_(std::move(inputs)), log_(log) {}
  ValuePtr input(const std::string& port) const override {
    auto it = inputs_.find(port);
    return it == inputs_.end() ? nullptr : it->second;
  }
  std::vector<std::string> input_ports() const override {
    std::vector<std::string> out;
    for (auto& [port, v] : inputs_) out.push_back(port);
    return out;
  }
  void set_output(const std::string&, ValuePtr) override {}
  void append_frame(const std::string&, ValuePtr, std::optional<double>) override {}
  const Params& params() const override { return t_.params; }
  Progress& progress() override { return *this; }
  Logger& log() override { return *this; }
  bool cancelled() const override { return false; }  // SIGTERM ends the process
  uint64_t seed() const override { return t_.seed; }
  std::optional<size_t> frame() const override { return std::nullopt; }
  std::filesystem::path work_dir() const override { return t_.work_dir; }
  int jobs() const override { return t_.jobs; }
  std::string node_id() const override { return t_.node_id; }
  std::string plan_id() const override { return t_.plan_id; }
  RankInfo rank_info() const override { return RankInfo{rank_, t_.ranks, t_.rendezvous, t_.across_machines}; }

  void update(double done, double total, const std::string& message) override {
    log_(fmt::format("rank {}: {:.0f}/{:.0f} {}\n", rank_, done, total, message));
  }
  void info(const std::string& msg) override { log_(fmt::format("rank {}: {}\n", rank_, msg)); }
  void warn(const std::string& msg) override { log_(fmt::format("rank {}: warning: {}\n", rank_, msg)); }

 private:
  const RankTask& t_;
  int rank_;
  std::map<std::string, ValuePtr> inputs_;
  const std::function<void(const std::string&)>& log_;
};
}  // namespace

void write_rank_placement(const std::filesystem::path& folder, int rank) {
  const nlohmann::json j{{"rank", rank}, {"host", host_name()}, {"pid", ::getpid()}};
  write_file_atomic(folder / fmt::format("rank_{}.json", rank), j.dump() + "\n");
}

void compute_rank(const RankTask& t, int rank, const std::function<void(const std::string& line)>& log,
                  const std::function<void()>& started) {
  if (rank < 1 || rank >= t.ranks)
    throw std::invalid_argument(fmt::format("rank {} of {}: the other ranks are 1 .. {}", rank, t.ranks, t.ranks - 1));
  const NodeType* type = Registry::global().find_node(t.node_type);
  if (!type) throw std::runtime_error(fmt::format("node type '{}' is not known here (a plugin not given with --plugin?)", t.node_type));
  DiskCache cache(t.cache_root, [&](const std::string& m) { log("warning: " + m + "\n"); });
  cache.take_lease();
  std::map<std::string, ValuePtr> inputs;
  for (auto& [port, k] : t.inputs) {
    inputs[port] = cache.load(k);
    if (!inputs[port])
      throw std::runtime_error(fmt::format("input '{}' ({}) is not in the cache {}: was it cleared while the node ran?", port,
                                           k.short_hex(), t.cache_root.string()));
  }
  std::unique_ptr<Node> node = type->make();
  RankContext ctx(t, rank, std::move(inputs), log);
  started();
  node->compute(ctx);
}

}  // namespace furrow
