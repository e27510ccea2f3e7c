#pragma once
// Console progress: live bars per running node on a terminal, plain
// timestamped lines otherwise, and the closing per-node summary table.
#include <cstdio>
#include <memory>

#include "graph/run/scheduler.h"

namespace furrow {

// `tty`: draw live bars (stderr is a terminal); `quiet`: only warnings and errors.
std::unique_ptr<Reporter> make_console_reporter(const Plan& plan, bool tty, bool quiet);

// A table of node, type, status, seconds, frames (and the reason for failures).
std::string summary_table(const Plan& plan, const std::vector<NodeResult>& results);

}  // namespace furrow
