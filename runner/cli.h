#pragma once
// Shared pieces of the furrow command line.
#include <atomic>
#include <string>
#include <vector>

namespace furrow::cli {

enum Exit { kOk = 0, kNodeFailed = 1, kUsage = 2, kInterrupted = 130 };

struct Common {
  std::vector<std::string> plugins;
  std::string cache;
  std::vector<std::string> sets;
};

struct RunArgs {
  std::string graph, out;
  int jobs = 2;
  bool keep_going = false, quiet = false;
  std::string mem_limit = "2G";
  size_t frames_in_flight = 0;
};

// Loads built-in nodes and plugins; prints the error and returns false on failure.
bool load_nodes(const Common& c);

int cmd_run(const Common& c, const RunArgs& a);
int cmd_validate(const Common& c, const std::string& graph);
int cmd_explain(const Common& c, const std::string& graph, bool keys = false);
int cmd_dot(const Common& c, const std::string& graph);
int cmd_nodes(const Common& c);
int cmd_describe(const Common& c, const std::string& type);
int cmd_cache(const Common& c, const std::string& action, const std::string& max_size);

extern std::atomic<bool> g_interrupted;
void install_interrupt_handler();

}  // namespace furrow::cli
