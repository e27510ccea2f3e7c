#pragma once
// Which part of a plan one process computes, when a run's work is spread
// over several processes on one shared cache: Slurm jobs and array tasks
// (`--executor slurm`) and `furrow run --shard I/N`.
//
// A process given a selection computes only the selected nodes, and of a
// selected foreach node only the frames of the chunks it owns. What the
// selected nodes need from unselected ones is read from the cache (and
// computed here only where its entry is missing or damaged, so a lost entry
// heals instead of failing the job). A foreach node computed in part stores
// its frames; its sequence entry is written by whichever process finds every
// frame present (the last task, or the run that gathers).
//
//   WorkSelection only(plan.nodes.size());
//   only.select(i);                                 // a whole node
//   only.select(j, FrameChunks{16, task, tasks});   // chunks task, task+tasks, ...
//   RunOptions opts; opts.only = &only;
#include <cstddef>
#include <map>
#include <vector>

namespace furrow {

// Frames in chunks of `per_chunk` (frames 0..per_chunk-1 are chunk 0); this
// process owns chunk c where c % parts == part.
struct FrameChunks {
  size_t per_chunk = 16;
  size_t part = 0;
  size_t parts = 1;
  bool owns(size_t frame) const { return (frame / per_chunk) % parts == part; }
};

class WorkSelection {
 public:
  explicit WorkSelection(size_t plan_nodes) : nodes_(plan_nodes, false) {}
  void select(size_t node) { nodes_.at(node) = true; }
  void select(size_t node, FrameChunks chunks) {
    nodes_.at(node) = true;
    frames_[node] = chunks;
  }
  bool wants(size_t node) const { return node < nodes_.size() && nodes_[node]; }
  // The chunks of a foreach node this process computes; nullptr: all frames.
  const FrameChunks* chunks(size_t node) const {
    auto it = frames_.find(node);
    return it == frames_.end() ? nullptr : &it->second;
  }
  size_t count() const {
    size_t n = 0;
    for (bool b : nodes_) n += b;
    return n;
  }

 private:
  std::vector<bool> nodes_;
  std::map<size_t, FrameChunks> frames_;
};

}  // namespace furrow
