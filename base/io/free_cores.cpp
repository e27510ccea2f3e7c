#include "base/io/free_cores.h"

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace furrow {

namespace {
// The "cpu" line of /proc/stat: all cores' time, and the idle part of it.
bool cpu_times(double& total, double& idle) {
  std::ifstream in("/proc/stat");
  std::string line;
  if (!std::getline(in, line) || line.rfind("cpu ", 0) != 0) return false;
  std::istringstream f(line.substr(4));
  total = idle = 0;
  double v = 0;
  for (int i = 0; f >> v; ++i) {
    total += v;
    if (i == 3 || i == 4) idle += v;  // idle, iowait
  }
  return total > 0;
}
}  // namespace

double free_cores(double seconds) {
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  double t0 = 0, i0 = 0, t1 = 0, i1 = 0;
  if (!cpu_times(t0, i0)) return cores;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  if (!cpu_times(t1, i1) || t1 <= t0) return cores;
  return cores * (i1 - i0) / (t1 - t0);
}

}  // namespace furrow
