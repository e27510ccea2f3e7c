// The pieces of distributed runs that need no cluster: how a plan is cut
// into jobs and arrays (graph/run/job_split.h), which frames a process given a
// WorkSelection computes, a shard's part (graph/run/shard.h), and a node's
// resources as the loader reads them.
#include <gtest/gtest.h>

#include <set>

#include "graph/run/job_split.h"
#include "graph/run/shard.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/sequence.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::GraphRun;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {
struct Planned {
  GraphDef graph;
  Plan plan;
  explicit Planned(const fs::path& file) : graph(load_graph(file.string(), {})), plan(make_plan(graph)) {}
  size_t at(const std::string& id) const {
    for (size_t i = 0; i < plan.nodes.size(); ++i)
      if (plan.nodes[i].id == id) return i;
    throw std::runtime_error("no plan node " + id);
  }
};

class Distributed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::load_all_nodes(); }
  TempDir dir;
};

// a -> b -> c is a chain (one job); r's 20 frames are an array; d reads both.
const char* kGraph = R"(nodes:
  a: {type: map.noise, params: {size: 8}}
  b: {type: map.blur, in: {map: a.map}}
  c: {type: map.blur, in: {map: b.map}, params: {sigma: 2}}
  r: {type: seq.range, params: {count: 20}}
  sq: {type: test.square, foreach: x, in: {x: r.values}}
  len: {type: seq.length, in: {frames: sq.y}}
  big: {type: map.blur, in: {map: c.map}, resources: {cpus: 4, mem: 2G, time: "1:00:00"}}
)";
}  // namespace

TEST_F(Distributed, ChainsShareAJobForeachNodesAreArraysSizedByTheirFrames) {
  Planned p(dir.write("g.yaml", kGraph));
  const std::vector<bool> pending(p.plan.nodes.size(), true);
  SplitOptions so;
  so.frames_per_task = 6;
  const auto jobs = split_into_jobs(p.plan, pending, static_frame_counts(p.plan), so);
  auto job_of = [&](const std::string& id) {
    for (size_t k = 0; k < jobs.size(); ++k)
      for (size_t i : jobs[k].nodes)
        if (i == p.at(id)) return k;
    ADD_FAILURE() << id << " is in no job";
    return size_t(0);
  };
  EXPECT_EQ(job_of("a"), job_of("b"));
  EXPECT_EQ(job_of("b"), job_of("c"));
  EXPECT_NE(job_of("c"), job_of("big")) << "other resources: a job of its own";
  EXPECT_EQ(jobs[job_of("big")].resources.cpus, 4);
  EXPECT_EQ(jobs[job_of("big")].resources.mem, "2G");
  const JobSpec& sq = jobs[job_of("sq")];
  ASSERT_TRUE(sq.array());
  ASSERT_TRUE(sq.frames.has_value());
  EXPECT_EQ(*sq.frames, 20u);
  EXPECT_EQ(sq.tasks, 4u) << "20 frames, 6 a task";
  EXPECT_NE(job_of("r"), job_of("sq")) << "an array is never grouped";
  EXPECT_NE(job_of("len"), job_of("sq"));
  // Every job comes after the jobs it waits for, which are its inputs'.
  for (size_t k = 0; k < jobs.size(); ++k)
    for (size_t a : jobs[k].after) EXPECT_LT(a, k);
  EXPECT_EQ(jobs[job_of("len")].after, std::vector<size_t>{job_of("sq")});
  EXPECT_EQ(jobs[job_of("sq")].after, std::vector<size_t>{job_of("r")});
  EXPECT_EQ(jobs[job_of("big")].after, std::vector<size_t>{job_of("c")});

  // Cached nodes are no job, and nothing waits for them.
  std::vector<bool> some = pending;
  some[p.at("a")] = some[p.at("b")] = some[p.at("r")] = false;
  const auto fewer = split_into_jobs(p.plan, some, static_frame_counts(p.plan), so);
  for (auto& j : fewer)
    for (size_t i : j.nodes) EXPECT_TRUE(some[i]) << p.plan.nodes[i].id;
  size_t nodes = 0;
  for (auto& j : fewer) nodes += j.nodes.size();
  EXPECT_EQ(nodes, p.plan.nodes.size() - 3);
}

TEST_F(Distributed, ArrayTasksComputeDisjointChunksThatTogetherAreTheWholeSequence) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 23}}
  sq: {type: test.square, foreach: x, in: {x: r.values}, params: {offset: 1}}
)");
  GraphRun whole(g, dir.path / "whole");
  const size_t tasks = 3, per = 4;
  for (size_t t = 0; t < tasks; ++t) {
    Planned p(g);
    WorkSelection only(p.plan.nodes.size());
    only.select(p.at("sq"), FrameChunks{per, t, tasks});
    RunOptions opts;
    opts.only = &only;
    GraphRun part(g, dir.path / "shared", opts);
    const NodeResult& r = part.exec->results()[part.index("sq")];
    EXPECT_EQ(r.status, NodeStatus::Computed);
    // Task t owns chunks t, t+3, ...: frames [4t, 4t+4), [4t+12, 4t+16), ...
    size_t expected = 0;
    for (size_t f = 0; f < 23; ++f) expected += (f / per) % tasks == t;
    EXPECT_EQ(r.frames, expected);
    EXPECT_EQ(r.sequence_frames, 23u);
    EXPECT_EQ(r.partial, t + 1 < tasks) << "the last task finds every frame and writes the sequence";
    // An unselected input is computed where the cache lacks it (the first
    // task), else read from the cache and not run.
    EXPECT_EQ(part.status("r"), t == 0 ? NodeStatus::Computed : NodeStatus::Pending);
  }
  // The shared cache now answers a plain run without computing a frame,
  // with the values of a run that computed it all.
  GraphRun after(g, dir.path / "shared");
  EXPECT_EQ(after.status("sq"), NodeStatus::Cached);
  auto a = value_cast<Sequence>(after.value("sq", "y")), b = value_cast<Sequence>(whole.value("sq", "y"));
  ASSERT_EQ(a->size(), 23u);
  for (size_t f = 0; f < 23; ++f) EXPECT_EQ(value_cast<Scalar>(a->at(f))->value, value_cast<Scalar>(b->at(f))->value);
}

TEST_F(Distributed, ShardsSplitFramesAndIndependentNodesAndLeaveWhatWaitsOnASequence) {
  Planned p(dir.write("g.yaml", kGraph));
  const std::vector<bool> pending(p.plan.nodes.size(), true);
  std::multiset<std::string> taken;
  for (size_t i = 0; i < 3; ++i) {
    const WorkSelection s = shard_selection(p.plan, pending, i, 3, 5);
    for (size_t n = 0; n < p.plan.nodes.size(); ++n)
      if (s.wants(n)) taken.insert(p.plan.nodes[n].id);
    ASSERT_NE(s.chunks(p.at("sq")), nullptr);
    EXPECT_EQ(s.chunks(p.at("sq"))->part, i);
    EXPECT_EQ(s.chunks(p.at("sq"))->parts, 3u);
    EXPECT_FALSE(s.wants(p.at("len"))) << "len reads all of sq: left to the gathering run";
  }
  EXPECT_EQ(taken.count("sq"), 3u) << "every shard takes its chunks";
  for (const char* id : {"a", "b", "c", "r", "big"}) EXPECT_EQ(taken.count(id), 1u) << id << ": exactly one shard";
  EXPECT_THROW(shard_selection(p.plan, pending, 3, 3, 5), std::invalid_argument);
}

TEST_F(Distributed, ResourcesAreReadAndCheckedAtTheirLineAndAreNotPartOfTheKey) {
  auto with = dir.write("with.yaml", "nodes:\n  n: {type: map.noise, params: {size: 8}, resources: {cpus: 3, mem: 500M, time: \"2-12:00:00\"}}\n");
  auto without = dir.write("without.yaml", "nodes:\n  n: {type: map.noise, params: {size: 8}}\n");
  Planned a(with), b(without);
  const NodeResources& r = a.graph.variants[0].nodes.at("n").resources;
  EXPECT_EQ(r.cpus, 3);
  EXPECT_EQ(r.mem, "500M");
  EXPECT_EQ(r.time, "2-12:00:00");
  EXPECT_EQ(a.plan.nodes[0].key, b.plan.nodes[0].key) << "where a node runs does not change what it computes";
  for (const char* bad : {"{cpus: 1.5}", "{cpus: 2000}", "{mem: 4GB}", "{mem: -1}", "{time: \"1:99:00\"}", "{time: soon}", "{time: 0}",
                          "[1, 2]"}) {
    auto f = dir.write("bad.yaml", std::string("nodes:\n  n:\n    type: map.noise\n    resources: ") + bad + "\n");
    try {
      load_graph(f.string(), {});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const GraphError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:4:"), std::string::npos) << bad << ": " << e.what();
    }
  }
}
