#include "graph/run/job_split.h"

#include <algorithm>
#include <map>

#include "graph/load/static_facts.h"

namespace furrow {

namespace {
bool same_resources(const NodeResources& a, const NodeResources& b) { return a.cpus == b.cpus && a.mem == b.mem && a.time == b.time; }
}  // namespace

std::vector<JobSpec> split_into_jobs(const Plan& plan, const std::vector<bool>& pending,
                                     const std::vector<std::optional<size_t>>& frames, const SplitOptions& opts) {
  const size_t n = plan.nodes.size();
  // Pending consumers of each node.
  std::vector<std::vector<size_t>> consumers(n);
  for (size_t i = 0; i < n; ++i)
    if (pending[i])
      for (size_t d : plan.nodes[i].deps) consumers[d].push_back(i);

  std::vector<JobSpec> jobs;
  std::vector<std::optional<size_t>> job_of(n);
  for (size_t i = 0; i < n; ++i) {  // plan order is upstream first
    if (!pending[i]) continue;
    const PlanNode& pn = plan.nodes[i];
    std::vector<size_t> pending_deps;
    for (size_t d : pn.deps)
      if (pending[d]) pending_deps.push_back(d);

    const int ranks = pn.def->type->spec.ranks(pn.def->params);
    if (!pn.foreach () && opts.group_chains && pending_deps.size() == 1 && ranks == 1) {
      const size_t d = pending_deps[0];
      JobSpec& up = jobs[*job_of[d]];
      if (!up.array() && up.ranks == 1 && consumers[d].size() == 1 && up.nodes.back() == d &&
          same_resources(up.resources, pn.def->resources)) {
        up.nodes.push_back(i);
        job_of[i] = *job_of[d];
        continue;
      }
    }
    JobSpec j;
    j.name = pn.id;
    j.nodes = {i};
    j.resources = pn.def->resources;
    j.ranks = ranks;
    if (pn.foreach()) {
      j.frames_per_task = std::max<size_t>(1, opts.frames_per_task);
      j.frames = i < frames.size() ? frames[i] : std::nullopt;
      const size_t wanted = j.frames ? (*j.frames + j.frames_per_task - 1) / j.frames_per_task : opts.tasks_when_unknown;
      j.tasks = std::clamp<size_t>(wanted, 1, std::max<size_t>(1, opts.max_tasks));
    }
    for (size_t d : pending_deps)
      if (std::find(j.after.begin(), j.after.end(), *job_of[d]) == j.after.end()) j.after.push_back(*job_of[d]);
    job_of[i] = jobs.size();
    jobs.push_back(std::move(j));
  }
  return jobs;
}

std::vector<std::optional<size_t>> static_frame_counts(const Plan& plan) {
  std::map<std::string, VariantFacts> by_label;
  for (const Variant& v : plan.graph->variants) by_label[v.label] = infer_static_facts(v, nullptr);
  std::vector<std::optional<size_t>> out(plan.nodes.size());
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const PlanNode& pn = plan.nodes[i];
    if (!pn.foreach() || pn.variants.empty()) continue;
    const VariantFacts& f = by_label[pn.variants.front()];
    if (auto it = f.foreach_frames.find(pn.graph_id); it != f.foreach_frames.end()) out[i] = it->second;
  }
  return out;
}

}  // namespace furrow
