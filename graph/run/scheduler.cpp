#include "graph/run/scheduler.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <tbb/flow_graph.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "base/io/attempt_folder.h"
#include "base/io/stale_view.h"
#include "graph/api/registry.h"
#include "graph/api/types/sequence.h"
#include "graph/run/rank_task.h"
#include "graph/run/rank_worker.h"
#include "graph/store/key_lock.h"

namespace furrow {

const char* status_name(NodeStatus s) {
  switch (s) {
    case NodeStatus::Pending: return "pending";
    case NodeStatus::Running: return "running";
    case NodeStatus::Computed: return "computed";
    case NodeStatus::Cached: return "cached";
    case NodeStatus::Failed: return "failed";
    case NodeStatus::Skipped: return "skipped";
  }
  return "?";
}

namespace {
struct NodeFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

// The ComputeContext a node sees for one call (the whole node, or one frame).
class Executor::Context final : public ComputeContext, public Progress, public Logger {
 public:
  Context(Executor& ex, size_t node, std::map<std::string, ValuePtr> inputs, std::optional<size_t> frame, Key key,
          const FrameSetup* setup = nullptr)
      : ex_(ex), node_(node), inputs_(std::move(inputs)), frame_(frame), key_(key), setup_(setup) {}

  std::vector<std::string> input_ports() const override {
    std::vector<std::string> out;
    for (auto& [port, v] : inputs_)
      if (v) out.push_back(port);
    return out;
  }
  ValuePtr input(const std::string& port) const override {
    auto it = inputs_.find(port);
    return it == inputs_.end() ? nullptr : it->second;
  }
  void set_output(const std::string& port, ValuePtr v) override {
    const auto& spec = ex_.plan_.nodes[node_].def->type->spec;
    const PortSpec* p = spec.find_output(port);
    if (!p) throw std::runtime_error(fmt::format("node sets an undeclared output '{}'", port));
    if (!v) throw std::runtime_error(fmt::format("node sets output '{}' to null", port));
    if (!type_accepts(p->type, v->type_name()))
      throw std::runtime_error(fmt::format("output '{}' is declared {} but the node produced {}", port, p->type, v->type_name()));
    outputs_[port] = std::move(v);
  }
  void append_frame(const std::string& port, ValuePtr v, std::optional<double> time) override {
    const auto& pn = ex_.plan_.nodes[node_];
    const PortSpec* p = pn.def->type->spec.find_output(port);
    if (!p) throw std::runtime_error(fmt::format("node appends to an undeclared output '{}'", port));
    if (p->type.rfind("seq<", 0) != 0) throw std::runtime_error(fmt::format("node appends frames to '{}', which is {}, not a sequence", port, p->type));
    if (frame_) throw std::runtime_error(fmt::format("append_frame('{}') in a per-frame call: a foreach node's outputs are sequences already", port));
    if (!v) throw std::runtime_error(fmt::format("node appends a null frame to '{}'", port));
    const std::string elem = p->type.substr(4, p->type.size() - 5);
    if (!type_accepts(elem, v->type_name()))
      throw std::runtime_error(fmt::format("output '{}' is declared {} but the node appended a {}", port, p->type, v->type_name()));
    if (outputs_.count(port)) throw std::runtime_error(fmt::format("node both sets and appends to output '{}'", port));
    auto& a = appended_[port];
    if (!a.keys.empty() && time.has_value() != !a.times.empty())
      throw std::runtime_error(fmt::format("node appends frames to '{}' with a time and without: all or none have one", port));
    if (time) a.times.push_back(*time);
    if (a.elem.empty()) a.elem = elem == "any" ? v->type_name() : elem;
    const Key k = frame_key(pn.out_keys.at(port), a.keys.size());
    ex_.cache_.store(k, *v, pn.def->type_name, pn.id, Durability::AtNextSync);  // synced in finish_appended
    a.keys.push_back(k);
  }
  // The appended outputs as sequences that refer to their frames.
  void finish_appended() {
    if (!appended_.empty()) ex_.cache_.sync();  // the frames on disk before the entry that lists them
    for (auto& [port, a] : appended_) {
      if (outputs_.count(port)) throw std::runtime_error(fmt::format("node both sets and appends to output '{}'", port));
      outputs_[port] = Sequence::referencing(a.elem, a.keys, ex_.cache_.frame_store(), a.times);
    }
  }
  const Params& params() const override { return ex_.plan_.nodes[node_].def->params; }
  Progress& progress() override { return *this; }
  Logger& log() override { return *this; }
  bool cancelled() const override { return ex_.stopped(); }
  uint64_t seed() const override { return key_.lo ^ (key_.hi << 1); }
  std::optional<size_t> frame() const override { return frame_; }
  std::filesystem::path work_dir() const override {
    auto d = ex_.cache_.work_dir(ex_.plan_.nodes[node_].key);
    make_folders(d);  // through a network client's stale view of a folder another client's gc removed
    return d;
  }
  int jobs() const override { return jobs_ > 0 ? jobs_ : ex_.opts_.jobs; }
  RankInfo rank_info() const override { return rank_; }
  // Rank 0 of a node with ranks: where the ranks meet, each one's threads.
  void set_rank(RankInfo r, int jobs) { rank_ = std::move(r), jobs_ = jobs; }
  std::string node_id() const override {
    return frame_ ? fmt::format("{} frame {}", ex_.plan_.nodes[node_].id, *frame_) : ex_.plan_.nodes[node_].id;
  }
  std::string plan_id() const override { return ex_.plan_.nodes[node_].id; }

  // Per-frame calls report progress at the frame level instead.
  void update(double done, double total, const std::string& message) override {
    if (!frame_) ex_.reporter_.progress(node_, done, total, message);
  }
  void info(const std::string& msg) override { ex_.reporter_.log(node_, false, frame_ ? fmt::format("frame {}: {}", *frame_, msg) : msg); }
  void warn(const std::string& msg) override { ex_.reporter_.log(node_, true, frame_ ? fmt::format("frame {}: {}", *frame_, msg) : msg); }

  const FrameSetup* frame_setup() const override { return setup_; }

  std::map<std::string, ValuePtr>& outputs() { return outputs_; }

 private:
  Executor& ex_;
  size_t node_;
  std::map<std::string, ValuePtr> inputs_;
  std::optional<size_t> frame_;
  Key key_;
  const FrameSetup* setup_ = nullptr;
  RankInfo rank_;
  int jobs_ = 0;  // 0: the run's
  std::map<std::string, ValuePtr> outputs_;
  struct Appended {
    std::string elem;
    std::vector<Key> keys;
    std::vector<double> times;  // none, or one per frame
  };
  std::map<std::string, Appended> appended_;
};

Executor::Executor(const Plan& plan, const DiskCache& cache, RunOptions opts, Reporter& reporter)
    : plan_(plan), cache_(cache), opts_(opts), reporter_(reporter), mem_(opts.mem_limit), results_(plan.nodes.size()) {
  if (opts_.jobs < 1) opts_.jobs = 1;
  if (opts_.frames_in_flight == 0) opts_.frames_in_flight = size_t(2 * opts_.jobs);
  for (size_t i = 0; i < plan.nodes.size(); ++i) locks_.push_back(std::make_unique<std::mutex>());
}

Executor::~Executor() = default;

bool Executor::failed() const {
  // A node skipped because an input could not be had (a NodeFailure) did
  // not give its outputs: the run failed, though no node of it threw.
  for (auto& r : results_)
    if (r.status == NodeStatus::Failed || (r.status == NodeStatus::Skipped && !interrupted())) return true;
  return false;
}

bool Executor::outputs_cached(size_t i) const {
  for (auto& [_, k] : plan_.nodes[i].out_keys)
    if (!cache_.contains(k)) return false;
  return true;
}

void Executor::run() {
  tbb::task_arena arena(opts_.jobs);
  arena.execute([&] {
    tbb::flow::graph g;
    tbb::flow::broadcast_node<tbb::flow::continue_msg> start(g);
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
    for (size_t i = 0; i < plan_.nodes.size(); ++i)
      nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          g, [this, i](const tbb::flow::continue_msg&) { run_node(i); }));
    for (size_t i = 0; i < plan_.nodes.size(); ++i) {
      if (plan_.nodes[i].deps.empty()) tbb::flow::make_edge(start, *nodes[i]);
      for (size_t d : plan_.nodes[i].deps) tbb::flow::make_edge(*nodes[d], *nodes[i]);
    }
    start.try_put(tbb::flow::continue_msg());
    g.wait_for_all();
  });
}

void Executor::run_node(size_t i) {
  // Runs on a flow-graph task once all upstream nodes are done. It always
  // returns normally, so dependents are always signalled: no hang on failure.
  NodeResult& r = results_[i];
  std::lock_guard<std::mutex> lk(*locks_[i]);
  if (r.status != NodeStatus::Pending) return;  // computed on demand already, or set_result()
  if (opts_.only && !opts_.only->wants(i)) return;  // another process's part of the plan
  for (size_t d : plan_.nodes[i].deps) {
    auto s = results_[d].status;
    if (s == NodeStatus::Failed || s == NodeStatus::Skipped) {
      r.status = NodeStatus::Skipped;
      r.error = fmt::format("upstream '{}' {}", plan_.nodes[d].id, status_name(s));
      reporter_.finished(i, r);
      return;
    }
  }
  if (stopped()) {
    r.status = NodeStatus::Skipped;
    r.error = interrupted() ? "interrupted" : "run stopped after a failure";
    reporter_.finished(i, r);
    return;
  }
  if (outputs_cached(i)) {
    r.status = NodeStatus::Cached;
    reporter_.finished(i, r);
    return;
  }
  compute_node(i);
}

ValuePtr Executor::get(size_t node, const std::string& port) {
  const Key& k = plan_.nodes[node].out_keys.at(port);
  if (auto v = mem_.get(k)) return v;
  if (auto v = cache_.load(k)) {
    mem_.put(k, v);
    return v;
  }
  // Not in memory, and the disk entry is missing or was corrupt: recompute.
  std::lock_guard<std::mutex> lk(*locks_[node]);
  if (auto v = mem_.get(k)) return v;
  if (results_[node].status == NodeStatus::Failed) throw NodeFailure(fmt::format("upstream '{}' failed", plan_.nodes[node].id));
  results_[node] = NodeResult{};
  compute_node(node);
  // Cached: another process computed it while this one waited for its lock.
  if (results_[node].status != NodeStatus::Computed && results_[node].status != NodeStatus::Cached)
    throw NodeFailure(fmt::format("upstream '{}' {}: {}", plan_.nodes[node].id, status_name(results_[node].status), results_[node].error));
  if (auto v = mem_.get(k)) return v;
  if (auto v = cache_.load(k)) return v;
  throw NodeFailure(fmt::format("output {}.{} could not be read back from the cache", plan_.nodes[node].id, port));
}

void Executor::store_output(size_t i, const Key& key, const ValuePtr& v) {
  // A sequence of frames that are all entries of this cache (a split or a
  // slice of a foreach output) is stored as their keys, not copied.
  const auto seq = value_cast<Sequence>(v);
  if (seq && seq->size() > 0 && seq->references_only(cache_.root()))
    cache_.store_frames(key, seq->elem_type, seq->frame_keys(), plan_.nodes[i].def->type_name, plan_.nodes[i].id, seq->times);
  else
    cache_.store(key, *v, plan_.nodes[i].def->type_name, plan_.nodes[i].id);
  mem_.put(key, v);
}

void Executor::compute_node(size_t i) {
  const PlanNode& pn = plan_.nodes[i];
  NodeResult& r = results_[i];
  r.status = NodeStatus::Running;
  reporter_.started(i);
  auto t0 = std::chrono::steady_clock::now();
  try {
    std::map<std::string, ValuePtr> inputs;
    for (auto& [port, in] : pn.inputs) inputs[port] = get(in.node, in.port);
    // One process at a time computes a node of a shared cache (key_lock.h);
    // one that waited for another finds its entries. Not for a share of a
    // node's frames: the array tasks of one node must run side by side, and
    // their chunks are disjoint.
    const bool in_part = opts_.only && opts_.only->chunks(i) && pn.foreach();
    std::optional<KeyLock> held;
    if (!in_part) held.emplace(cache_.root() / "locks", pn.key.hex(), [this] { return stopped(); });
    if (held && held->waited() && outputs_cached(i)) {
      r.status = NodeStatus::Cached;
      r.seconds = seconds_since(t0);
      reporter_.finished(i, r);
      return;
    }
    check_whole_sequences(i, inputs);
    // Isolation keeps nested parallel work inside this node from stealing
    // other nodes' tasks while this thread holds the node's lock.
    tbb::this_task_arena::isolate([&] {
      if (pn.foreach()) {
        compute_frames(i, inputs);  // records a span per frame
      } else {
        const auto started = std::chrono::steady_clock::now();
        compute_once(i, inputs);
        timeline_.record(i, started, std::chrono::steady_clock::now(), std::nullopt);
      }
    });
    r.status = NodeStatus::Computed;
    save_recipe(i);
  } catch (const Cancelled&) {
    r.status = NodeStatus::Skipped;
    r.error = interrupted() ? "interrupted" : "cancelled";
  } catch (const NodeFailure& e) {
    r.status = NodeStatus::Skipped;
    r.error = e.what();
  } catch (const std::exception& e) {
    r.status = NodeStatus::Failed;
    r.error = e.what();
    if (!opts_.keep_going) stop_ = true;
  }
  r.seconds = seconds_since(t0);
  reporter_.finished(i, r);
}

void Executor::check_whole_sequences(size_t i, const std::map<std::string, ValuePtr>& inputs) {
  const PlanNode& pn = plan_.nodes[i];
  for (const PortSpec& p : pn.def->type->spec.inputs()) {
    if (p.holds_whole.empty()) continue;
    if (std::find(pn.def->foreach_ports.begin(), pn.def->foreach_ports.end(), p.name) != pn.def->foreach_ports.end()) continue;
    const auto it = inputs.find(p.name);
    const auto seq = it == inputs.end() ? nullptr : value_cast<Sequence>(it->second);
    if (!seq || seq->size() == 0) continue;
    // The first frame's size for every frame's: what one load costs to know.
    const uint64_t frame = seq->at(0)->byte_size(), total = frame * seq->size();
    if (total > mem_.limit())
      reporter_.log(i, true, fmt::format("holds all of its input '{}' in memory ({}): {} frames of about {}, {} in all, more than "
                                         "--mem-limit {}", p.name, p.holds_whole, seq->size(), format_size(frame),
                                         format_size(total), format_size(mem_.limit())));
  }
}

void Executor::compute_once(size_t i, const std::map<std::string, ValuePtr>& inputs) {
  const PlanNode& pn = plan_.nodes[i];
  Context ctx(*this, i, inputs, std::nullopt, pn.key);
  if (const int ranks = pn.def->type->spec.ranks(pn.def->params); ranks > 1)
    compute_ranked(i, ctx, ranks);
  else
    pn.def->type->make()->compute(ctx);
  ctx.finish_appended();
  for (auto& o : pn.def->type->spec.outputs()) {
    auto it = ctx.outputs().find(o.name);
    if (it == ctx.outputs().end()) throw std::runtime_error(fmt::format("the node did not set its output '{}'", o.name));
    store_output(i, pn.out_keys.at(o.name), it->second);
  }
}

// How long the other ranks may take to start (load the modules, read the
// inputs; under srun, wait for their allocation's step).
constexpr double kRankStartSeconds = 600;

void Executor::compute_ranked(size_t i, Context& ctx, int ranks) {
  const PlanNode& pn = plan_.nodes[i];
  // A folder new to every attempt, c10d's file store must be new to the
  // ranks that meet in it, and this attempt's alone: another machine may run
  // the same node at once (a cache on a filesystem without locks across
  // clients). Its logs stay; a dead attempt's go with the next on its host.
  const AttemptFolder attempt(ctx.work_dir() / "ranks", AttemptFolder::OnExit::Keep);
  const std::filesystem::path& folder = attempt.path();
  RankTask t;
  t.node_type = pn.def->type_name, t.node_id = ctx.node_id(), t.plan_id = pn.id;
  t.key = pn.key, t.seed = ctx.seed(), t.ranks = ranks;
  // Here the ranks share this run's threads; a Slurm task has its own CPUs.
  t.jobs = opts_.rank_launch == RankLaunch::Srun ? opts_.jobs : std::max(1, opts_.jobs / ranks);
  t.across_machines = opts_.rank_launch == RankLaunch::Srun;
  t.cache_root = cache_.root(), t.work_dir = ctx.work_dir(), t.rendezvous = folder / "rendezvous";
  t.params = pn.def->params;
  for (auto& [port, in] : pn.inputs) {
    const Key k = plan_.nodes[in.node].out_keys.at(in.port);
    if (!cache_.contains(k)) store_output(in.node, k, ctx.input(port));  // the other ranks read it there
    t.inputs[port] = k;
  }
  write_rank_task(folder / "task.json", t);
  write_rank_placement(folder, 0);
  ctx.set_rank(RankInfo{0, ranks, t.rendezvous, t.across_machines}, t.jobs);
  RankProcesses others(opts_.rank_command, opts_.rank_launch, folder, folder / "task.json", ranks, t.jobs);
  if (!others.wait_started(folder, ranks, kRankStartSeconds, [this] { return stopped(); })) throw Cancelled();
  ctx.info(fmt::format("{} ranks, {} thread(s) each: rank 0 here, the others {} (their logs: {})", ranks, t.jobs,
                       opts_.rank_launch == RankLaunch::Srun ? "by srun" : "as child processes", folder.string()));
  try {
    pn.def->type->make()->compute(ctx);
  } catch (const Cancelled&) {
    throw;  // the others are stopped as `others` goes
  } catch (const std::exception& e) {
    results_[i].ranks = rank_placements(folder);
    throw std::runtime_error(others.failure(e.what()));
  }
  others.wait();
  results_[i].ranks = rank_placements(folder);
  std::string where;
  for (auto& p : results_[i].ranks) where += (where.empty() ? "" : ", ") + p;
  ctx.info("ranks: " + where);
}

// A foreach node's frames: the sequences it iterates, the frames this
// process owns (all, or its chunks: WorkSelection), their keys; each frame
// computed (or found in the node's packs), stored in a pack; then the
// sequence entries that list them.
class Executor::FrameRun {
 public:
  FrameRun(Executor& ex, size_t i, const std::map<std::string, ValuePtr>& inputs)
      : ex_(ex), i_(i), pn_(ex.plan_.nodes[i]), spec_(pn_.def->type->spec), inputs_(inputs) {
    for (auto& port : pn_.def->foreach_ports) {
      auto s = value_cast<Sequence>(inputs.at(port));
      if (!s) throw std::runtime_error(fmt::format("foreach input '{}' is not a sequence", port));
      if (!seqs_.empty() && s->size() != n_)
        throw std::runtime_error(fmt::format("foreach inputs disagree in length: '{}' has {} frames, others {}", port, s->size(), n_));
      n_ = s->size();
      seqs_[port] = s;
    }
    part_ = ex.opts_.only ? ex.opts_.only->chunks(i) : nullptr;
    for (size_t f = 0; f < n_; ++f)
      if (!part_ || part_->owns(f)) mine_.push_back(f);
    NodeResult& r = ex.results_[i];
    r.frames = mine_.size();
    r.sequence_frames = n_;
    r.partial = part_ != nullptr;
    fkeys_.resize(n_);
    for (size_t f = 0; f < n_; ++f) fkeys_[f] = frame_key(pn_.key, f);
    node_ = pn_.def->type->make();
  }

  // Every frame this process owns, frames_in_flight at a time, in order for
  // the progress bar.
  void compute_mine() {
    // The frames go to a pack of this node's (graph/store/frame_pack.h), opened by
    // the first frame that computes; the ones already in its packs (an
    // interrupted run's, or another task's share) are found without a probe
    // of the disk per frame.
    ex_.cache_.scan_packs(pn_.key);
    const size_t taken = mine_.size();
    size_t next = 0, done = 0;
    ex_.reporter_.progress(i_, 0, double(taken), "frames");
    tbb::parallel_pipeline(
        ex_.opts_.frames_in_flight,
        tbb::make_filter<void, size_t>(tbb::filter_mode::serial_in_order,
                                       [&](tbb::flow_control& fc) -> size_t {
                                         if (next >= taken || ex_.stopped()) {
                                           fc.stop();
                                           return 0;
                                         }
                                         return mine_[next++];
                                       }) &
            tbb::make_filter<size_t, size_t>(tbb::filter_mode::parallel, [&](size_t f) -> size_t { return compute_frame(f); }) &
            tbb::make_filter<size_t, void>(tbb::filter_mode::serial_in_order, [&](size_t) {
              ++done;
              ex_.reporter_.progress(i_, double(done), double(taken), "frames");
            }));
    if (ex_.stopped() && done < taken) throw Cancelled();
    ex_.results_[i_].frames_cached = cached_;
  }

  // One sync for every frame computed, before the entries that list them
  // (and before another process, a Slurm task's gatherer, reads them). A
  // share of the frames: the sequence entries are written by the process
  // that finds every frame present (the last task to finish, or the run that
  // gathers, which verifies each frame as it reuses it).
  void store_sequences() {
    if (pack_) pack_->sync();
    if (any_loose_) ex_.cache_.sync();
    if (part_) {
      ex_.cache_.scan_packs(pn_.key);  // the other tasks' packs, as they are now
      for (size_t f = 0; f < n_; ++f)
        for (auto& o : spec_.outputs())
          if (!ex_.cache_.has_frame(frame_out(f, o.name))) return;
      ex_.results_[i_].partial = false;
    }
    for (auto& o : spec_.outputs()) {
      std::vector<Key> keys(n_);
      for (size_t f = 0; f < n_; ++f) keys[f] = frame_out(f, o.name);
      ex_.cache_.store_frames(pn_.out_keys.at(o.name), o.type, keys, pn_.def->type_name, pn_.id);
    }
  }

 private:
  Key frame_out(size_t f, const std::string& port) const { return output_key(fkeys_[f], port); }

  size_t compute_frame(size_t f) {
    if (ex_.stopped()) return f;
    bool all = true;
    for (auto& o : spec_.outputs()) all = all && ex_.cache_.has_frame(frame_out(f, o.name));
    if (all) {  // finished before an interruption
      ++cached_;
      return f;
    }
    // The first computed frame's bar includes the node's setup.
    const auto started = std::chrono::steady_clock::now();
    std::call_once(setup_once_, [&] { build_setup(); });
    std::map<std::string, ValuePtr> in = inputs_;
    for (auto& [port, s] : seqs_) in[port] = s->at(f);
    Context ctx(ex_, i_, std::move(in), f, fkeys_[f], setup_.get());
    try {
      node_->compute(ctx);
      for (auto& o : spec_.outputs()) {
        auto it = ctx.outputs().find(o.name);
        if (it == ctx.outputs().end()) throw std::runtime_error(fmt::format("the node did not set its output '{}'", o.name));
        // Synced with all the others in store_sequences().
        std::call_once(pack_once_, [&] { pack_ = ex_.cache_.open_pack(pn_.key); });
        if (ex_.cache_.store_packed(*pack_, pn_.key, frame_out(f, o.name), *it->second, pn_.def->type_name, pn_.id)) any_loose_ = true;
      }
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("frame {}: {}", f, e.what()));
    }
    ex_.timeline_.record(i_, started, std::chrono::steady_clock::now(), f);
    return f;
  }

  // The node's per-run setup, built by the first frame that has to compute
  // (none when all are cached), with the iterated ports unset.
  void build_setup() {
    std::map<std::string, ValuePtr> shared = inputs_;
    for (auto& [port, s] : seqs_) shared.erase(port);
    Context sctx(ex_, i_, std::move(shared), std::nullopt, pn_.key);
    setup_ = node_->setup(sctx);
  }

  Executor& ex_;
  const size_t i_;
  const PlanNode& pn_;
  const NodeSpec& spec_;
  const std::map<std::string, ValuePtr>& inputs_;
  std::map<std::string, std::shared_ptr<const Sequence>> seqs_;
  size_t n_ = 0;
  const FrameChunks* part_ = nullptr;
  std::vector<size_t> mine_;
  std::vector<Key> fkeys_;
  std::unique_ptr<Node> node_;
  std::once_flag setup_once_, pack_once_;
  std::unique_ptr<const FrameSetup> setup_;
  std::unique_ptr<FramePackWriter> pack_;
  std::atomic<bool> any_loose_{false};
  std::atomic<size_t> cached_{0};
};

void Executor::compute_frames(size_t i, const std::map<std::string, ValuePtr>& inputs) {
  FrameRun frames(*this, i, inputs);
  frames.compute_mine();
  frames.store_sequences();
}

void Executor::save_recipe(size_t i) const {
  const PlanNode& pn = plan_.nodes[i];
  nlohmann::ordered_json j;
  j["id"] = pn.id;
  j["type"] = pn.def->type_name;
  j["version"] = pn.def->type->spec.version();
  j["key"] = pn.key.hex();
  j["foreach"] = pn.def->foreach_ports;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (auto& [name, v] : pn.def->params.all()) params[name] = param_value_text(v);
  j["params"] = params;
  nlohmann::ordered_json ins = nlohmann::ordered_json::object();
  for (auto& [port, in] : pn.inputs)
    ins[port] = {{"from", in.from}, {"key", plan_.nodes[in.node].out_keys.at(in.port).hex()}};
  j["inputs"] = ins;
  // What explain reads to say why a node recomputes: not worth a sync (a
  // recipe lost to a power cut makes explain say "no record").
  write_file_atomic_unsynced(cache_.recipe_path(pn.recipe_id), j.dump(2));
}

}  // namespace furrow
