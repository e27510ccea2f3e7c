#pragma once
// What each worker did when, for the run page's timeline: the executor
// records one span per node computation and per computed foreach frame;
// bars() merges a worker's back-to-back frames of one node into one bar, so
// a 10,000-frame node is a handful of bars, not 10,000.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

namespace furrow {

struct TimelineBar {
  size_t node = 0;
  int worker = 0;           // oneTBB's thread index in the arena (0 .. jobs-1)
  double start = 0, end = 0;  // seconds since the recorder was made (the run's start)
  bool frames = false;      // a foreach node's frames (else the whole node)
  size_t first_frame = 0, last_frame = 0, frame_count = 0;
};

class Timeline {
 public:
  Timeline() : origin_(std::chrono::steady_clock::now()) {}
  using Clock = std::chrono::steady_clock;

  // Thread-safe; `frame` is empty for a whole-node span.
  void record(size_t node, Clock::time_point start, Clock::time_point end, std::optional<size_t> frame);
  // Spans of one node and worker closer than `gap` seconds merged, in start order.
  std::vector<TimelineBar> bars(double gap = 0.005) const;

 private:
  Clock::time_point origin_;
  mutable std::mutex mu_;
  std::vector<TimelineBar> spans_;
};

// The calling thread's worker index for the timeline (0 outside an arena).
int current_worker();

}  // namespace furrow
