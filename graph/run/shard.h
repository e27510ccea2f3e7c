#pragma once
// `furrow run --shard I/N`: a deterministic 1/N of a plan's work, for array
// systems other than Slurm (or N shells): N processes on one shared cache,
// each given its I, then one plain run that gathers and exports.
//
// Shard I takes the chunks c of every pending foreach node's frames with
// c % N == I (chunks of frames_per_chunk frames) and every N-th pending
// plain node (by plan order), of the work that does not wait on a pending
// foreach node: what reads a whole sequence that the shards are still
// computing is left to the gathering run (or to a second round of shards,
// which finds those sequences complete). What a shard's work needs from
// upstream it computes on demand, so two shards may both compute a shared
// upstream node: same key, same bytes, one rename wins.
#include <cstddef>
#include <vector>

#include "graph/run/plan.h"
#include "graph/run/work_selection.h"

namespace furrow {

WorkSelection shard_selection(const Plan& plan, const std::vector<bool>& pending, size_t index, size_t count,
                              size_t frames_per_chunk);

}  // namespace furrow
