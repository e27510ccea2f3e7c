#pragma once
// Bridges a training loop's hooks to a node's context: a progress bar with
// epoch, loss terms and throughput, a log line per epoch, cancellation, and
// the checkpoint folder in the node's work area.
#include <fmt/format.h>

#include <string>

#include "graph/api/node.h"
#include "graph/api/types/metrics.h"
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
    h.on_epoch = [this](const EpochStats& e) {
      const std::string terms = e.kl != 0 ? fmt::format(" (recon {:.4g}, KL {:.4g})", e.recon, e.kl) : "";
      ctx_.log().info(fmt::format("{} epoch {}/{}: loss {:.5g}{}, {:.1f} samples/s", what_, e.epoch, epochs_, e.loss, terms,
                                  e.samples_per_second));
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
};

}  // namespace furrow
