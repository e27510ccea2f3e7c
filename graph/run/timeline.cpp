#include "graph/run/timeline.h"

#include <tbb/task_arena.h>

#include <algorithm>

namespace furrow {

int current_worker() {
  const int w = tbb::this_task_arena::current_thread_index();
  return w == tbb::task_arena::not_initialized ? 0 : w;
}

void Timeline::record(size_t node, Clock::time_point start, Clock::time_point end, std::optional<size_t> frame) {
  TimelineBar b;
  b.node = node;
  b.worker = current_worker();
  b.start = std::chrono::duration<double>(start - origin_).count();
  b.end = std::chrono::duration<double>(end - origin_).count();
  if (frame) b.frames = true, b.first_frame = b.last_frame = *frame, b.frame_count = 1;
  std::lock_guard lock(mu_);
  spans_.push_back(b);
}

std::vector<TimelineBar> Timeline::bars(double gap) const {
  std::vector<TimelineBar> spans;
  {
    std::lock_guard lock(mu_);
    spans = spans_;
  }
  std::sort(spans.begin(), spans.end(), [](const TimelineBar& a, const TimelineBar& b) {
    return std::tie(a.node, a.worker, a.start) < std::tie(b.node, b.worker, b.start);
  });
  std::vector<TimelineBar> out;
  for (const TimelineBar& s : spans) {
    if (!out.empty()) {
      TimelineBar& last = out.back();
      if (last.frames && s.frames && last.node == s.node && last.worker == s.worker && s.start - last.end <= gap) {
        last.end = std::max(last.end, s.end);
        last.first_frame = std::min(last.first_frame, s.first_frame);
        last.last_frame = std::max(last.last_frame, s.last_frame);
        last.frame_count += s.frame_count;
        continue;
      }
    }
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const TimelineBar& a, const TimelineBar& b) { return a.start < b.start; });
  return out;
}

}  // namespace furrow
