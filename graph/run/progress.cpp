#include "graph/run/progress.h"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <ctime>
#include <map>
#include <mutex>
#include <thread>

namespace furrow {

namespace {

std::string timestamp() {
  auto now = std::chrono::system_clock::now();
  std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  localtime_r(&t, &tm);
  return fmt::format("{:%H:%M:%S}", tm);
}

class ConsoleReporter final : public Reporter {
 public:
  ConsoleReporter(const Plan& plan, bool tty, bool quiet) : plan_(plan), tty_(tty), quiet_(quiet) {
    if (tty_) drawer_ = std::thread([this] { draw_loop(); });
  }
  ~ConsoleReporter() override {
    {
      std::lock_guard<std::mutex> lk(mu_);
      done_ = true;
    }
    cv_.notify_all();
    if (drawer_.joinable()) drawer_.join();
    std::lock_guard<std::mutex> lk(mu_);
    clear_bars();
    std::fflush(stderr);
  }

  void started(size_t n) override {
    std::lock_guard<std::mutex> lk(mu_);
    active_[n] = Bar{0, 0, "", std::chrono::steady_clock::now(), {}};
    if (!tty_ && !quiet_) line(fmt::format("{}: started ({})", plan_.nodes[n].id, plan_.nodes[n].def->type_name));
  }
  void progress(size_t n, double done, double total, const std::string& msg) override {
    std::lock_guard<std::mutex> lk(mu_);
    auto it = active_.find(n);
    if (it == active_.end()) return;
    Bar& b = it->second;
    b.done = done;
    b.total = total;
    b.msg = msg;
    if (!tty_ && !quiet_) {
      // Plain logs: at most one progress line per node every 5 s, plus the last one.
      auto now = std::chrono::steady_clock::now();
      if (done > 0 && (done >= total || now - b.last_line > std::chrono::seconds(5))) {
        b.last_line = now;
        line(fmt::format("{}: {:.0f}/{:.0f} {}", plan_.nodes[n].id, done, total, msg));
      }
    }
  }
  void finished(size_t n, const NodeResult& r) override {
    std::lock_guard<std::mutex> lk(mu_);
    active_.erase(n);
    const auto& id = plan_.nodes[n].id;
    // The engine names the node and its type; a node's own message says what went wrong.
    if (r.status == NodeStatus::Failed) line(fmt::format("error: node '{}' ({}) failed: {}", id, plan_.nodes[n].def->type_name, r.error));
    else if (quiet_) return;
    else if (r.status == NodeStatus::Computed)
      line(fmt::format("{}: computed in {:.2f}s{}", id, r.seconds,
                       plan_.nodes[n].foreach() ? fmt::format(" ({} frames, {} reused)", r.frames, r.frames_cached) : ""));
    else if (r.status == NodeStatus::Skipped) line(fmt::format("{}: skipped ({})", id, r.error));
    else if (!tty_ && r.status == NodeStatus::Cached) line(fmt::format("{}: cached", id));
  }
  void log(size_t n, bool warning, const std::string& msg) override {
    std::lock_guard<std::mutex> lk(mu_);
    if (quiet_ && !warning) return;
    line(fmt::format("{}{}: {}", warning ? "warning: " : "", plan_.nodes[n].id, msg));
  }
  void message(bool warning, const std::string& msg) override {
    std::lock_guard<std::mutex> lk(mu_);
    if (quiet_ && !warning) return;
    line(fmt::format("{}{}", warning ? "warning: " : "", msg));
  }

 private:
  struct Bar {
    double done, total;
    std::string msg;
    std::chrono::steady_clock::time_point start, last_line;
  };

  // Prints a log line (above the bars on a terminal). Caller holds mu_.
  void line(const std::string& text) {
    clear_bars();
    std::fprintf(stderr, "[%s] %s\n", timestamp().c_str(), text.c_str());
    if (tty_) draw_bars();
    std::fflush(stderr);
  }
  void clear_bars() {
    for (int k = 0; k < drawn_; ++k) std::fputs("\x1b[1A\x1b[2K", stderr);
    drawn_ = 0;
  }
  void draw_bars() {
    int shown = 0;
    for (auto& [n, b] : active_) {
      if (shown == 8) break;
      double frac = b.total > 0 ? std::min(1.0, b.done / b.total) : 0;
      int fill = int(frac * 24);
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - b.start).count();
      std::string bar = std::string(size_t(fill), '#') + std::string(size_t(24 - fill), '-');
      std::string count = b.total > 0 ? fmt::format("{:.0f}/{:.0f}", b.done, b.total) : "";
      std::fprintf(stderr, "  %-28.28s [%s] %3.0f%% %s %s %.1fs\n", plan_.nodes[n].id.c_str(), bar.c_str(), frac * 100,
                   count.c_str(), b.msg.c_str(), secs);
      ++shown;
    }
    drawn_ = shown;
  }
  void draw_loop() {
    std::unique_lock<std::mutex> lk(mu_);
    while (!done_) {
      cv_.wait_for(lk, std::chrono::milliseconds(200));
      if (done_) break;
      clear_bars();
      draw_bars();
      std::fflush(stderr);
    }
  }

  const Plan& plan_;
  bool tty_, quiet_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_ = false;
  int drawn_ = 0;
  std::map<size_t, Bar> active_;
  std::thread drawer_;
};

}  // namespace

std::unique_ptr<Reporter> make_console_reporter(const Plan& plan, bool tty, bool quiet) {
  return std::make_unique<ConsoleReporter>(plan, tty, quiet);
}

std::string summary_table(const Plan& plan, const std::vector<NodeResult>& results) {
  size_t w = 4;
  for (auto& n : plan.nodes) w = std::max(w, n.id.size());
  w = std::min<size_t>(w, 48);
  std::string out = fmt::format("{:<{}}  {:<18}  {:<8}  {:>8}  {:>7}\n", "node", w, "type", "status", "seconds", "frames");
  double total = 0;
  std::map<std::string, int> counts;
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& r = results[i];
    total += r.seconds;
    counts[status_name(r.status)]++;
    std::string frames = plan.nodes[i].foreach() && r.status == NodeStatus::Computed ? std::to_string(r.frames) : "";
    out += fmt::format("{:<{}}  {:<18}  {:<8}  {:>8.2f}  {:>7}{}\n", plan.nodes[i].id, w, plan.nodes[i].def->type_name,
                       status_name(r.status), r.seconds, frames,
                       r.error.empty() ? "" : "  (" + r.error.substr(0, 120) + ")");
  }
  std::string c;
  for (auto& [s, n] : counts) c += fmt::format("{}{} {}", c.empty() ? "" : ", ", n, s);
  out += fmt::format("{} nodes: {}; {:.2f}s of node time\n", plan.nodes.size(), c, total);
  return out;
}

}  // namespace furrow
