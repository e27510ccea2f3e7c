#pragma once
// Bridges a training loop's hooks to a node's context: a progress bar with
// epoch, loss terms and throughput, a log line per epoch, cancellation, and
// the checkpoint folder in the node's work area.
#include <fmt/format.h>
#include <string>

#include "base/io/free_cores.h"
#include "base/io/this_process.h"
#include "graph/api/node.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/learning/data_parallel.h"
#include "nodes/stages/learning/training_hooks.h"

namespace furrow {

// libtorch's intra-op threads for training. One by default: measured on 2
// cores (furrow-bench-learning), a second thread adds 15-30% on an idle
// machine but costs 3-4x as soon as another process keeps one core busy,
// because every operation's parallel region waits at a barrier for the
// thread that shares its core (OMP_WAIT_POLICY=passive only trades the idle
// speed for it). One thread also leaves the other core to the graph's other
// nodes, and the result does not depend on --jobs.
inline constexpr const char* kTrainingThreadsDoc =
    "libtorch intra-op threads (0: --jobs); more than 1 helps only on an otherwise idle machine";

// The `threads` param's value, 0 meaning the run's --jobs.
inline int training_threads(const ComputeContext& ctx, int requested) { return requested > 0 ? requested : ctx.jobs(); }

// What the ranks param's doc says, for vae.train and wen.train alike.
inline constexpr const char* kTrainingRanksDoc =
    "processes that train together, data-parallel: each takes its share of every batch, the gradients are summed "
    "(through shared memory on one machine, c10d's Gloo all-reduce across machines) and every rank keeps one model. "
    "Here: child processes sharing --jobs; under --executor slurm: the job's tasks, placed by Slurm. Batch norm takes "
    "the whole batch's statistics and dropout the whole batch's masks, so the model is one process's but for "
    "floating-point order (docs/cluster.md: Training on several processes)";

// The data-parallel part of a training's options for this call: alone, or
// rank r of the node's ranks (ComputeContext::rank_info).
inline DataParallel data_parallel_of(const ComputeContext& ctx) {
  const RankInfo r = ctx.rank_info();
  DataParallel p;
  p.ranks = r.ranks, p.rank = r.rank, p.rendezvous = r.rendezvous.string();
  if (r.across_machines) p.host = host_name();
  return p;
}

// Warns, before a training starts, when its intra-op threads (on each of
// its ranks on this machine) are more than the cores nobody uses: every
// operation then waits at its end for the thread that shares a core
// (measured: 2 threads with one of 2 cores busy, 0.35× their idle rate;
// ranks of 1 thread do not: 2 ranks with one core busy train at about one
// thread's idle rate). Only rank 0 looks, once, and nothing changes: the
// thread count decides the bits of the model, so it stays what the graph says.
inline void warn_if_cores_are_busy(ComputeContext& ctx, int threads, const DataParallel& p) {
  if (p.rank != 0 || threads < 2) return;
  const int wanted = threads * (ctx.rank_info().across_machines ? 1 : p.ranks);  // the threads on this machine
  const double free = free_cores(0.2);
  if (free + 0.5 < wanted)
    ctx.log().warn(
        fmt::format("{} training threads but about {:.1f} cores free: each operation waits for the slowest "
                    "thread; on this machine now one thread trains faster ({})",
                    wanted, free, ctx.set_advice("threads", "1")));
}

class TrainingProgress {
 public:
  TrainingProgress(ComputeContext& ctx, std::string what, int epochs) : ctx_(ctx), what_(std::move(what)), epochs_(epochs) {}

  TrainingHooks hooks() {
    TrainingHooks h;
    h.checkpoint_dir = ctx_.work_dir();
    h.check_cancelled = [this] { ctx_.check_cancelled(); };
    h.on_batch = [this](int epoch, int batch, int batches, double loss) {
      ctx_.progress().update(double(epoch - 1) + double(batch) / batches, epochs_,
                             fmt::format("{} epoch {}/{} batch {}/{} loss {:.4g}", what_, epoch, epochs_, batch, batches, loss));
    };
    h.on_resume = [this](int epoch) {
      last_epoch_ = epoch;
      ctx_.log().info(fmt::format("{}: resumed from the checkpoint after epoch {}", what_, epoch));
    };
    h.on_epoch = [this](const EpochStats& e) {
      last_epoch_ = e.epoch;
      const std::string terms = e.kl != 0 ? fmt::format(" (recon {:.4g}, KL {:.4g})", e.recon, e.kl) : "";
      ctx_.log().info(fmt::format("{} epoch {}/{}: loss {:.5g}{}, {:.1f} samples/s{}", what_, e.epoch, epochs_, e.loss, terms,
                                  e.samples_per_second, rank_times(e)));
      ctx_.progress().update(e.epoch, epochs_, fmt::format("{} epoch {}/{} loss {:.4g}", what_, e.epoch, epochs_, e.loss));
    };
    return h;
  }

  // The loss per epoch as a table: what the run page draws as training
  // curves. Columns epoch, loss, recon, kl (VAE) or epoch, loss (WEN); no
  // times, so the output is the same on every run with the same seed (the
  // throughput is in the metrics and the log).
  static std::shared_ptr<Table> history_table(const std::vector<EpochStats>& h, bool with_terms) {
    auto t = std::make_shared<Table>();
    t->columns = {"epoch", "loss"};
    if (with_terms) t->columns.insert(t->columns.end(), {"recon", "kl"});
    for (const auto& e : h) {
      std::vector<Cell> row{double(e.epoch), e.loss};
      if (with_terms) row.insert(row.end(), {e.recon, e.kl});
      t->rows.push_back(std::move(row));
    }
    return t;
  }

  // Runs `train`; with ranks, a failure (most often another rank's: a lost
  // connection) says that the checkpoint stays and how to go on from it.
  template <class F>
  auto with_resume_advice(const DataParallel& p, F&& train) {
    if (p.ranks < 2) return train();
    try {
      return train();
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{} ({}: the same command resumes from the node's last checkpoint{})", e.what(), what_,
                                           last_epoch_ > 0 ? fmt::format(", after epoch {}", last_epoch_) : ""));
    }
  }

  // "; ranks: 0 1.21 s (all-reduce 4%), 1 1.20 s (5%)", or "" alone.
  static std::string rank_times(const EpochStats& e) {
    std::string out;
    for (size_t r = 0; r < e.ranks.size(); ++r) {
      const auto& t = e.ranks[r];
      const double share = t.seconds > 0 ? 100 * t.communication_seconds / t.seconds : 0;
      out += fmt::format("{}{} {:.2f} s ({}{:.0f}%)", r == 0 ? "; ranks: " : ", ", r, t.seconds, r == 0 ? "all-reduce " : "", share);
    }
    return out;
  }
  // With ranks, what the run page's metrics show of them over the epochs
  // this run trained: PREFIX_allreduce_share (the gradient sum's share of
  // every rank's epoch time), and per rank PREFIX_rankR_epoch_seconds and
  // PREFIX_rankR_allreduce_share. Nothing alone.
  static void set_rank_metrics(Metrics& m, const std::string& prefix, const std::vector<EpochStats>& h) {
    std::vector<EpochStats::RankTime> sums;
    for (const auto& e : h)
      for (size_t r = 0; r < e.ranks.size(); ++r) {
        if (sums.size() <= r) sums.resize(r + 1);
        sums[r].seconds += e.ranks[r].seconds, sums[r].communication_seconds += e.ranks[r].communication_seconds;
      }
    if (sums.empty()) return;
    double seconds = 0, communication = 0, epochs = 0;
    for (const auto& e : h) epochs += e.ranks.empty() ? 0 : 1;
    for (size_t r = 0; r < sums.size(); ++r) {
      seconds += sums[r].seconds, communication += sums[r].communication_seconds;
      m.set(fmt::format("{}_rank{}_epoch_seconds", prefix, r), sums[r].seconds / epochs);
      m.set(fmt::format("{}_rank{}_allreduce_share", prefix, r), sums[r].seconds > 0 ? sums[r].communication_seconds / sums[r].seconds : 0);
    }
    m.set(prefix + "_allreduce_share", seconds > 0 ? communication / seconds : 0);
  }

  // Samples per second over the epochs this run trained (resumed epochs included).
  static double mean_throughput(const std::vector<EpochStats>& h) {
    double seconds = 0, samples = 0;
    for (const auto& e : h) seconds += e.seconds, samples += e.seconds * e.samples_per_second;
    return seconds > 0 ? samples / seconds : 0;
  }

 private:
  ComputeContext& ctx_;
  std::string what_;
  int epochs_;
  int last_epoch_ = 0;  // the last checkpointed (what a rerun resumes after)
};

}  // namespace furrow
