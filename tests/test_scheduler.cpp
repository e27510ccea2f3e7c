// The scheduler and cache, in-process: reuse, selective recompute, corrupt
// entries, failures, cancellation, sweeps, foreach order and determinism.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <unordered_set>

#include "base/geometry/mesh_arrays.h"
#include "base/io/attempt_folder.h"
#include "base/io/publish_folder.h"
#include "base/io/this_process.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "graph/store/cache_entry.h"
#include "graph/store/frame_pack.h"
#include "graph/store/key_lock.h"
#include "graph/store/pack_index.h"
#include "graph/store/run_lease.h"
#include "nodes/stages/transfer/deformation_transfer.h"
#include "nodes/values/float_map.h"
#include "nodes/values/image.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::GraphRun;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {
class Scheduler : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::load_all_nodes(); }
  TempDir dir;
  fs::path cache() const { return dir.path / "cache"; }
  size_t lines(const std::string& file) const {
    std::string t = test::read_text(dir.path / file);
    return size_t(std::count(t.begin(), t.end(), '\n'));
  }
};

const char* kChain = R"(nodes:
  r: {type: seq.range, params: {count: 12}}
  sq: {type: test.square, foreach: x, in: {x: r.values}, params: {offset: 1}}
  len: {type: seq.length, in: {frames: sq.y}}
  other: {type: map.noise, params: {size: 16}}
  blur: {type: map.blur, in: {map: other.map}}
)";
}  // namespace

TEST_F(Scheduler, SecondRunComputesNothing) {
  auto g = dir.write("g.yaml", kChain);
  GraphRun first(g, cache());
  EXPECT_EQ(first.count(NodeStatus::Computed), 5u);
  GraphRun second(g, cache());
  EXPECT_EQ(second.count(NodeStatus::Computed), 0u);
  EXPECT_EQ(second.count(NodeStatus::Cached), 5u);
  EXPECT_EQ(value_cast<Int>(second.value("len", "count"))->value, 12);
}

TEST_F(Scheduler, ChangingOneParamRecomputesExactlyItsDownstream) {
  auto g = dir.write("g.yaml", kChain);
  GraphRun first(g, cache());
  GraphRun changed(g, cache(), {}, {"sq.offset=2"});
  EXPECT_EQ(changed.status("r"), NodeStatus::Cached);
  EXPECT_EQ(changed.status("sq"), NodeStatus::Computed);
  EXPECT_EQ(changed.status("len"), NodeStatus::Computed);
  EXPECT_EQ(changed.status("other"), NodeStatus::Cached);
  EXPECT_EQ(changed.status("blur"), NodeStatus::Cached);
  EXPECT_EQ(changed.count(NodeStatus::Computed), 2u);
  auto y = value_cast<Sequence>(changed.value("sq", "y"));
  EXPECT_EQ(value_cast<Scalar>(y->at(3))->value, 3.0 * 3.0 + 2);
}

// The entry format in one place: what encode writes, peek and decode read
// back, and each kind of damage is named for what it is.
TEST(CacheEntry, RoundTripsAndNamesEachFault) {
  TempDir d;
  EntryHeader h;
  h.key = {0x0123456789abcdefull, 0xfedcba9876543210ull};
  h.type = "scalar", h.type_version = 3, h.node_type = "seq.range", h.node_id = "r", h.written = 1700000000;
  const std::string payload = "payload bytes", file = encode_entry(h, payload);
  const DecodedEntry back = decode_entry(file);
  ASSERT_EQ(back.fault, EntryFault::None);
  EXPECT_EQ(back.header.key, h.key);
  EXPECT_EQ(back.header.type, "scalar");
  EXPECT_EQ(back.header.type_version, 3u);
  EXPECT_EQ(back.header.node_type, "seq.range");
  EXPECT_EQ(back.header.node_id, "r");
  EXPECT_EQ(back.header.written, 1700000000);
  EXPECT_EQ(back.payload, payload);

  auto write = [&](const std::string& bytes) {
    const fs::path p = d.path / "e.frc";
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  };
  const EntryPeek peek = peek_entry(write(file));
  EXPECT_EQ(peek.fault, EntryFault::None);
  EXPECT_EQ(peek.header.node_id, "r");
  EXPECT_EQ(peek.file_size, file.size());

  std::string flipped = file;
  flipped[file.size() - 12] ^= 0x20;  // inside the payload: only the checksum can tell
  EXPECT_EQ(peek_entry(write(flipped)).fault, EntryFault::None);
  EXPECT_EQ(decode_entry(flipped).fault, EntryFault::ChecksumMismatch);
  const std::string cut = file.substr(0, file.size() - 5);
  EXPECT_EQ(peek_entry(write(cut)).fault, EntryFault::Truncated);
  EXPECT_NE(decode_entry(cut).fault, EntryFault::None);
  std::string magic = file;
  magic[0] = 'X';
  EXPECT_EQ(decode_entry(magic).fault, EntryFault::BadMagic);
  EXPECT_EQ(peek_entry(write(magic)).fault, EntryFault::BadMagic);
  std::string format = file;
  format[8] = 9;
  EXPECT_EQ(decode_entry(format).fault, EntryFault::UnknownFormat);
  EXPECT_EQ(peek_entry(d.path / "absent.frc").fault, EntryFault::Missing);
  EXPECT_STREQ(describe(EntryFault::ChecksumMismatch), "checksum mismatch");
}

namespace {
// An entry of `bytes` payload bytes under key {1, i}.
std::string numbered_record(uint64_t i, size_t bytes) {
  EntryHeader h;
  h.key = {1, i};
  h.type = "test.bytes", h.node_type = "test", h.node_id = "n";
  return encode_entry(h, std::string(bytes, char('a' + i % 26)));
}
}  // namespace

TEST(FramePack, ParallelWritersRecordsAllScanBackAndATornTailEndsTheScan) {
  TempDir d;
  fs::path file;
  {
    FramePackWriter w(d.path / "g");
    file = w.path();
    std::vector<std::thread> writers;
    for (uint64_t t = 0; t < 2; ++t)
      writers.emplace_back([&, t] {
        for (uint64_t i = t; i < 1000; i += 2) w.append(numbered_record(i, 1 + (i * 37) % 3000));
      });
    for (auto& t : writers) t.join();
    w.sync();
  }
  std::vector<bool> seen(1000, false);
  uint64_t last_start = 0;
  const uint64_t end = scan_pack(file, 0, [&](const PackedRecord& r) {
    EXPECT_EQ(r.fault, EntryFault::None);
    const uint64_t i = r.header.key.lo;
    EXPECT_EQ(r.payload, std::string(1 + (i * 37) % 3000, char('a' + i % 26))) << i;
    EXPECT_FALSE(seen[i]) << i;
    seen[i] = true;
    last_start = r.at.offset;
    return true;
  });
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 1000);
  EXPECT_EQ(end, fs::file_size(file));
  // A crash halfway through the last record: the scan stops at its start,
  // which is where a later scan of the grown file goes on.
  fs::resize_file(file, last_start + 20);
  size_t whole = 0;
  EXPECT_EQ(scan_pack(file, 0, [&](const PackedRecord&) { return ++whole > 0; }), last_start);
  EXPECT_EQ(whole, 999u);
  EXPECT_EQ(scan_pack(d.path / "absent.frp", 7, [](const PackedRecord&) { return true; }), 7u);
}

TEST(FramePack, ADamagedRecordIsReportedOnceAndTheOnesAfterItStillCount) {
  TempDir d;
  std::vector<PackedEntry> at;
  {
    FramePackWriter w(d.path / "g");
    for (uint64_t i = 0; i < 5; ++i) at.push_back(w.append(numbered_record(i, 100)));
  }
  furrow::test::damage_packed(at[2]);
  const Key group{9, 9};
  std::vector<Key> reported;
  auto damaged = [&](const Key& k, const std::string& node_id, const std::string& why) {
    reported.push_back(k);
    EXPECT_EQ(node_id, "n");
    EXPECT_NE(why.find("checksum mismatch in "), std::string::npos) << why;
  };
  PackIndex first;
  first.scan(d.path / "g", group, damaged);
  ASSERT_EQ(reported, (std::vector<Key>{Key{1, 2}}));
  for (uint64_t i : {0, 1, 3, 4}) {
    const auto slot = first.find(Key{1, i});
    ASSERT_TRUE(slot) << i;
    EXPECT_EQ(slot->group, group);
    EXPECT_EQ(slot->at.offset, at[i].offset);
  }
  EXPECT_FALSE(first.find(Key{1, 2}));
  EXPECT_EQ(first.groups_of({Key{1, 0}, Key{1, 2}, Key{1, 4}}), std::vector<Key>{group});
  // Set aside: another process's scan steps over it without a word, and a
  // record appended later (its frame recomputed) is found by a rescan.
  PackIndex second;
  second.scan(d.path / "g", group, damaged);
  EXPECT_EQ(reported.size(), 1u);
  EXPECT_FALSE(second.find(Key{1, 2}));
  {
    FramePackWriter again(d.path / "g");
    again.append(numbered_record(2, 100));
  }
  second.scan(d.path / "g", group, damaged);
  EXPECT_TRUE(second.find(Key{1, 2}));
  EXPECT_EQ(reported.size(), 1u);
}

TEST_F(Scheduler, AForeachsFramesLiveInOnePackThatLsListsAndGcTakesWhole) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 40}}
  sq: {type: test.square, foreach: x, in: {x: r.values}}
)");
  { GraphRun run(g, cache()); ASSERT_EQ(run.count(NodeStatus::Failed), 0u); }
  size_t packs = 0, loose_frames = 0;
  for (const auto& e : DiskCache(cache()).list()) {
    if (e.type == "furrow.frame-pack") {
      ++packs;
      EXPECT_EQ(e.node_id, "sq");
    }
    loose_frames += e.node_id == "sq" && e.type == "scalar";
  }
  EXPECT_EQ(packs, 1u);
  EXPECT_EQ(loose_frames, 0u);
  EXPECT_EQ(furrow::test::packed_frames(cache(), "sq").size(), 40u);
  // gc takes the pack as one entry: every frame is recomputed, none is lost half-way.
  DiskCache(cache()).gc(0);
  GraphRun again(g, cache());
  EXPECT_EQ(again.status("sq"), NodeStatus::Computed);
  EXPECT_EQ(again.exec->results()[again.index("sq")].frames_cached, 0u);
  auto y = value_cast<Sequence>(again.value("sq", "y"));
  for (size_t i = 0; i < 40; ++i) EXPECT_DOUBLE_EQ(value_cast<Scalar>(y->at(i))->value, double(i * i));
}

TEST_F(Scheduler, ANodeThatHoldsAWholeSequenceIsToldWhereItWouldNotFitTheMemoryLimit) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 200}}
  sq: {type: test.square, foreach: x, in: {x: r.values}}
  sum: {type: test.sum_all, in: {values: sq.y}}
)");
  auto holds = [](const std::vector<std::string>& warnings) {
    return std::count_if(warnings.begin(), warnings.end(), [](const std::string& w) {
      return w.find("holds all of its input 'values' in memory (they are summed together): 200 frames of about") != std::string::npos;
    });
  };
  RunOptions small;
  small.mem_limit = 1024;  // 200 scalars of 8 bytes or more do not fit
  {
    GraphRun run(g, cache(), small);
    ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
    EXPECT_DOUBLE_EQ(value_cast<Scalar>(run.value("sum", "sum"))->value, 199.0 * 200 * 399 / 6);
    EXPECT_EQ(holds(run.reporter.node_warnings), 1) << ::testing::PrintToString(run.reporter.node_warnings);
  }
  GraphRun roomy(g, cache() / "other");  // 2 GiB: fits, nothing said
  EXPECT_EQ(holds(roomy.reporter.node_warnings), 0);
  // The builtin that does it, and declarations that cannot hold.
  EXPECT_FALSE(builtin_registry().find_node("image.row")->spec.find_input("images")->holds_whole.empty());
  EXPECT_TRUE(builtin_registry().find_node("seq.length")->spec.find_input("frames")->holds_whole.empty());  // counts, streams
  EXPECT_THROW(NodeSpec("t.x", "1", "").input("a", "scalar", "").holds_whole_sequence("a", "why"), std::logic_error);
  EXPECT_THROW(NodeSpec("t.x", "1", "").holds_whole_sequence("b", "why"), std::logic_error);
}

TEST_F(Scheduler, CorruptEntryIsDetectedAndRecomputedWithSameResult) {
  auto g = dir.write("g.yaml", kChain);
  Key key;
  Key content;
  {
    GraphRun first(g, cache());
    auto i = first.index("blur");
    key = first.plan.nodes[i].out_keys.at("map");
    content = first.value("blur", "map")->content_key();
  }
  fs::path entry = DiskCache(cache()).entry_path(key);
  {  // flip one payload byte: header and size still look fine
    std::fstream f(entry, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(std::streamoff(fs::file_size(entry) / 2));
    f.put('\x5a');
  }
  GraphRun second(g, cache());
  EXPECT_EQ(second.value("blur", "map")->content_key(), content);
  ASSERT_FALSE(second.reporter.warnings.empty());
  EXPECT_NE(second.reporter.warnings[0].find("corrupt"), std::string::npos);
  EXPECT_EQ(second.status("blur"), NodeStatus::Computed);

  fs::resize_file(entry, fs::file_size(entry) - 10);  // truncated
  GraphRun third(g, cache());
  EXPECT_EQ(third.status("blur"), NodeStatus::Computed);
  EXPECT_EQ(third.status("other"), NodeStatus::Cached);
  EXPECT_EQ(third.value("blur", "map")->content_key(), content);
}

TEST_F(Scheduler, FailureNamesNodeSkipsDependentsAndStopsTheRun) {
  auto g = dir.write("g.yaml", R"(nodes:
  bad: {type: test.fail}
  after: {type: test.sleep, in: {x: bad.y}, params: {seconds: 0}}
  slow: {type: test.sleep, params: {seconds: 20}}
)");
  auto t0 = std::chrono::steady_clock::now();
  RunOptions o;
  o.jobs = 2;
  GraphRun run(g, cache(), o);
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(run.status("bad"), NodeStatus::Failed);
  EXPECT_NE(run.exec->results()[run.index("bad")].error.find("deliberate failure"), std::string::npos);
  EXPECT_EQ(run.status("after"), NodeStatus::Skipped);
  EXPECT_EQ(run.status("slow"), NodeStatus::Skipped);  // cancelled, not run to the end
  EXPECT_LT(secs, 15.0) << "the slow node should have been cancelled";
}

TEST_F(Scheduler, KeepGoingFinishesIndependentBranches) {
  auto g = dir.write("g.yaml", R"(nodes:
  bad: {type: test.fail}
  after: {type: test.sleep, in: {x: bad.y}, params: {seconds: 0}}
  slow: {type: test.sleep, params: {seconds: 0.3}}
)");
  RunOptions o;
  o.keep_going = true;
  GraphRun run(g, cache(), o);
  EXPECT_EQ(run.status("bad"), NodeStatus::Failed);
  EXPECT_EQ(run.status("after"), NodeStatus::Skipped);
  EXPECT_EQ(run.status("slow"), NodeStatus::Computed);
}

TEST_F(Scheduler, InterruptStopsSlowNodeAndLeavesNoEntry) {
  auto g = dir.write("g.yaml", "nodes:\n  slow: {type: test.sleep, params: {seconds: 30}}\n  next: {type: test.sleep, in: {x: slow.y}}\n");
  std::atomic<bool> interrupt{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    interrupt = true;
  });
  RunOptions o;
  o.interrupt = &interrupt;
  auto t0 = std::chrono::steady_clock::now();
  GraphRun run(g, cache(), o);
  stopper.join();
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(run.status("slow"), NodeStatus::Skipped);
  EXPECT_EQ(run.status("next"), NodeStatus::Skipped);
  EXPECT_LT(secs, 15.0);
  EXPECT_FALSE(run.cache->contains(run.plan.nodes[run.index("slow")].out_keys.at("y")));
  size_t leftovers = 0;
  for (auto& e : fs::directory_iterator(cache() / "tmp")) leftovers += e.is_regular_file();
  EXPECT_EQ(leftovers, 0u);
}

TEST_F(Scheduler, ForeachOver200FramesEqualsSequentialLoopInOrder) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 200, start: -3, step: 0.37}}
  sq: {type: test.square, foreach: x, in: {x: r.values}, params: {offset: 0.5}}
)");
  RunOptions o;
  o.jobs = 2;
  o.frames_in_flight = 3;
  GraphRun run(g, cache(), o);
  auto y = value_cast<Sequence>(run.value("sq", "y"));
  ASSERT_EQ(y->size(), 200u);
  for (size_t i = 0; i < 200; ++i) {
    double x = -3 + 0.37 * double(i);
    EXPECT_DOUBLE_EQ(value_cast<Scalar>(y->at(i))->value, x * x + 0.5) << "frame " << i;
  }
  EXPECT_EQ(run.exec->results()[run.index("sq")].frames, 200u);
}

// Node::setup: built once per run for all frames, from the shared inputs
// only; not at all when every frame is cached; again when a shared input
// changes.
TEST_F(Scheduler, AForeachNodesSetupIsBuiltOncePerRunAndNeverWhenCached) {
  const std::string log = (dir.path / "setup.log").string();
  auto g = dir.write("g.yaml", std::string(R"(nodes:
  r: {type: seq.range, params: {count: 40, start: 1}}
  one: {type: test.sleep, params: {seconds: 0}}
  two: {type: test.sleep, in: {x: one.y}, params: {seconds: 0}}
  f: {type: test.affine, foreach: x, in: {a: two.y, x: r.values}, params: {b: 0.5, log: ")") + log + R"("}}
)");
  RunOptions o;
  o.jobs = 2;
  o.frames_in_flight = 4;
  GraphRun first(g, cache(), o);
  EXPECT_EQ(lines("setup.log"), 1u);
  auto y = value_cast<Sequence>(first.value("f", "y"));
  ASSERT_EQ(y->size(), 40u);
  for (size_t i = 0; i < 40; ++i) EXPECT_DOUBLE_EQ(value_cast<Scalar>(y->at(i))->value, 2.0 * double(i + 1) + 0.5) << i;
  GraphRun second(g, cache(), o);
  EXPECT_EQ(second.status("f"), NodeStatus::Cached);
  EXPECT_EQ(lines("setup.log"), 1u);
  GraphRun changed(g, cache(), o, {"f.b=1.5"});  // a new key: 40 frames again, one setup
  EXPECT_EQ(changed.status("f"), NodeStatus::Computed);
  EXPECT_EQ(lines("setup.log"), 2u);
}

// transfer.expression over a sequence: the registration, closest points and
// the reference's factorization are its per-run setup, so N expressions
// factorize once (each frame alone did before), and give what one call per
// expression gives.
TEST_F(Scheduler, TransferExpressionOverFramesFactorizesOnce) {
  auto g = dir.write("g.yaml", R"(nodes:
  ref: {type: face.procedural, params: {rows: 30}}
  tgt: {type: face.procedural, params: {rows: 45}}
  ref_n: {type: face.instance, in: {model: ref.model}}
  tgt_n: {type: face.instance, in: {model: tgt.model}, params: {identity: [0.8, -0.5, 0.3]}}
  weights:
    type: face.expression_set
    in: {model: tgt.model}
    params: {expressions: [jawOpen=0.5, browInnerUp_L=1+browInnerUp_R=1, mouthSmile_L=1, eyeBlink_R=1]}
  tgt_e:
    type: face.instance
    foreach: expression
    in: {model: tgt.model, expression: weights.expressions}
    params: {identity: [0.8, -0.5, 0.3]}
  dt:
    type: transfer.expression
    foreach: target_expression
    in: {reference: ref_n.mesh, target_neutral: tgt_n.mesh, target_expression: tgt_e.mesh,
         reference_model: ref.model, target_model: tgt.model}
  third: {type: seq.item, in: {frames: tgt_e.mesh}, params: {index: 2}}
  dt_one:
    type: transfer.expression
    in: {reference: ref_n.mesh, target_neutral: tgt_n.mesh, target_expression: third.item,
         reference_model: ref.model, target_model: tgt.model}
)");
  RunOptions o;
  o.jobs = 2;
  const long before = DeformationTransfer::factorizations();
  GraphRun run(g, cache(), o);
  EXPECT_EQ(DeformationTransfer::factorizations() - before, 2);  // dt's 4 frames once, dt_one once (was 5)
  auto frames = value_cast<Sequence>(run.value("dt", "expression"));
  ASSERT_EQ(frames->size(), 4u);
  const Eigen::MatrixX3d a = positions_of(value_cast<Mesh>(frames->at(2))->mesh);
  const Eigen::MatrixX3d b = positions_of(value_cast<Mesh>(run.value("dt_one", "expression"))->mesh);
  EXPECT_EQ(a, b);                                    // the shared setup changes nothing
  EXPECT_GT((a - positions_of(value_cast<Mesh>(run.value("ref_n", "mesh"))->mesh)).norm(), 1.0);  // cm: it moved
}

// Node::hash in use: face.facewarehouse's key covers the files it reads
// (each tester's shape.bs, the topology OBJ), not the rest of the root.
TEST_F(Scheduler, FaceWarehouseKeyFollowsTheFilesItReadsOnly) {
  const fs::path root = dir.path / "fw";
  auto put = [&](const fs::path& rel, const std::string& text) {
    fs::create_directories((root / rel).parent_path());
    std::ofstream(root / rel) << text;
  };
  put("Tester_1/Blendshape/shape.bs", "shapes");
  put("Tester_1/TrainingPose/pose_0.obj", "topology");
  put("Tester_1/TrainingPose/pose_5.obj", "another pose");
  auto g = dir.write("g.yaml", "nodes:\n  fw: {type: face.facewarehouse, params: {root: \"" + root.string() + "\"}}\n");
  auto key = [&] { return make_plan(load_graph(g.string())).nodes.at(0).key; };
  const Key k0 = key();
  put("Tester_1/TrainingPose/pose_5.obj", "edited");   // not read
  put("Tester_2/Blendshape/shape.bs", "not listed");   // not a listed tester
  EXPECT_EQ(key(), k0);
  put("Tester_1/Blendshape/shape.bs", "shapes, edited");
  const Key k1 = key();
  EXPECT_NE(k1, k0);
  put("Tester_1/TrainingPose/pose_0.obj", "topology, edited");
  EXPECT_NE(key(), k1);
}

// The node types no shipped graph uses, run: map.resize (area averaging
// keeps an all-valid map's mean when halving), tensor.from_mesh (a per-vertex
// property to a map and, through tensor.to_mesh, back), capture.thumbnail (a
// captured frame's video picture).
TEST_F(Scheduler, MapResizeTensorFromMeshAndCaptureThumbnailRun) {
  auto g = dir.write("g.yaml", R"(nodes:
  noise: {type: map.noise, params: {size: 32}}
  half: {type: map.resize, in: {map: noise.map}, params: {size: 16}}
  face: {type: face.procedural, params: {rows: 40}}
  wrinkles:
    type: face.wrinkles
    in: {model: face.model}
    params: {expressions: [browInnerUp_L=1, browInnerUp_R=1]}
  map: {type: tensor.from_mesh, in: {mesh: wrinkles.coarse}, params: {size: 128}}
  back: {type: tensor.to_mesh, in: {mesh: wrinkles.coarse, map: map.map}, params: {property: sampled}}
  one: {type: face.subjects, in: {model: face.model}, params: {count: 1}}
  capture:
    type: capture.synthesize
    in: {model: face.model, identities: one.identities}
    params: {seconds: 0.5, fps: 10, video_width: 64, video_height: 80, expressions: [jawOpen]}
  ingest: {type: capture.ingest, in: {captures: capture.captures}, params: {thumbnail_width: 48}}
  first: {type: seq.item, in: {frames: ingest.frames}, params: {index: 0}}
  thumb: {type: capture.thumbnail, in: {frame: first.item}}
)");
  GraphRun run(g, cache());
  ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
  const auto big = value_cast<FloatMap>(run.value("noise", "map")), small = value_cast<FloatMap>(run.value("half", "map"));
  ASSERT_EQ(small->width, 16);
  ASSERT_EQ(small->height, 16);
  double mb = 0, ms = 0;
  for (float x : big->data) mb += x;
  for (float x : small->data) ms += x;
  EXPECT_NEAR(ms / double(small->data.size()), mb / double(big->data.size()), 1e-5);

  const auto mesh = value_cast<Mesh>(run.value("back", "mesh"));
  const Eigen::VectorXd truth = scalar_property(*mesh, "displacement"), sampled = scalar_property(*mesh, "sampled");
  ASSERT_GT(truth.cwiseAbs().maxCoeff(), 0.01);  // cm: the brow raise wrinkles
  EXPECT_GT(truth.dot(sampled) / truth.squaredNorm(), 0.95);  // the fitted map keeps the depth (0.999 at the learning's size)

  const auto thumb = value_cast<Image>(run.value("thumb", "image"));
  EXPECT_EQ(thumb->width, 48);
  EXPECT_GT(thumb->height, 0);
  EXPECT_NE(*std::min_element(thumb->pixels.begin(), thumb->pixels.end()), *std::max_element(thumb->pixels.begin(), thumb->pixels.end()));
}

// metrics.merge takes its inputs under the names the graph gives them: a
// name ending in '_' prefixes that input's metrics, another only labels it;
// two inputs that give one name are an error naming both.
TEST_F(Scheduler, MetricsMergePrefixesByInputNameAndRefusesACollision) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 8}}
  quarter: {type: seq.split, in: {frames: r.values}, params: {test_fraction: 0.25, block: 1}}
  half: {type: seq.split, in: {frames: r.values}, params: {test_fraction: 0.5, block: 1}}
  merged: {type: metrics.merge, in: {half_: half.metrics, quarter: quarter.metrics}}
  clash: {type: metrics.merge, in: {one: half.metrics, other: quarter.metrics}}
)");
  GraphRun run(g, cache());
  const auto m = value_cast<Metrics>(run.value("merged", "metrics"));
  ASSERT_TRUE(m->find("half_frames_test") && m->find("frames_test"));
  EXPECT_EQ(*m->find("half_frames_test"), 4.0);
  EXPECT_EQ(*m->find("frames_test"), 2.0);
  EXPECT_EQ(run.status("clash"), NodeStatus::Failed);
  EXPECT_NE(run.exec->results()[run.index("clash")].error.find("inputs 'one' and 'other' both give 'frames_train'"), std::string::npos)
      << run.exec->results()[run.index("clash")].error;
}

TEST_F(Scheduler, ForeachFailureNamesTheFrameAndKeepsFinishedFrames) {
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 40}}
  sq: {type: test.square, foreach: x, in: {x: r.values}, params: {log: ")" + (dir.path / "calls.txt").string() + R"("}}
  f: {type: test.fail, foreach: x, in: {x: sq.y}, params: {frame: 17}}
)");
  RunOptions o;
  o.jobs = 1;
  GraphRun run(g, cache(), o);
  EXPECT_EQ(run.status("f"), NodeStatus::Failed);
  EXPECT_NE(run.exec->results()[run.index("f")].error.find("frame 17"), std::string::npos);
  EXPECT_EQ(lines("calls.txt"), 40u);
  GraphRun again(g, cache(), o);  // sq is cached whole; f fails again at frame 17
  EXPECT_EQ(again.status("sq"), NodeStatus::Cached);
  EXPECT_EQ(lines("calls.txt"), 40u);
}

TEST_F(Scheduler, SweepComputesSharedUpstreamOnce) {
  std::string log = (dir.path / "calls.txt").string();
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 5}}
  up: {type: test.square, foreach: x, in: {x: r.values}, params: {log: ")" + log + R"("}}
  down: {type: test.square, foreach: x, in: {x: up.y}}
sweep:
  grid: {down.offset: [0, 1, 2]}
)");
  GraphRun run(g, cache());
  EXPECT_EQ(run.plan.nodes.size(), 5u);  // r, up, and three downs
  EXPECT_EQ(lines("calls.txt"), 5u);     // up ran once per frame, not once per variant
  EXPECT_EQ(run.count(NodeStatus::Computed), 5u);
}

TEST_F(Scheduler, SameGraphSameSeedIdenticalOutputs) {
  auto g = dir.write("g.yaml", R"(nodes:
  t: {type: seq.range, params: {count: 6, step: 0.1}}
  n: {type: map.noise, foreach: z, in: {z: t.values}, params: {size: 32, seed: 11}}
  b: {type: map.blur, foreach: map, in: {map: n.map}, params: {sigma: 1.5}}
)");
  RunOptions o;
  o.jobs = 2;
  GraphRun a(g, dir.path / "c1", o), b(g, dir.path / "c2", o);
  EXPECT_EQ(a.value("b", "map")->content_key(), b.value("b", "map")->content_key());
  GraphRun c(g, dir.path / "c3", o, {"n.seed=12"});
  EXPECT_NE(a.value("b", "map")->content_key(), c.value("b", "map")->content_key());
}

TEST_F(Scheduler, TinyMemoryLimitStillGivesCorrectValues) {
  auto g = dir.write("g.yaml", kChain);
  RunOptions o;
  o.mem_limit = 1;  // nothing fits: every value is re-read from disk
  GraphRun run(g, cache(), o);
  EXPECT_EQ(value_cast<Int>(run.value("len", "count"))->value, 12);
  EXPECT_EQ(run.exec->memory().bytes(), 0u);
}

TEST_F(Scheduler, InterruptedForeachResumesFromFinishedFrames) {
  std::string log = (dir.path / "calls.txt").string();
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 30}}
  s: {type: test.sleep, foreach: x, in: {x: r.values}, params: {seconds: 0.05, log: ")" + log + R"("}}
)");
  std::atomic<bool> interrupt{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    interrupt = true;
  });
  RunOptions o;
  o.jobs = 1;
  o.interrupt = &interrupt;
  GraphRun first(g, cache(), o);
  stopper.join();
  ASSERT_EQ(first.status("s"), NodeStatus::Skipped);
  size_t done_before = lines("calls.txt");
  ASSERT_GT(done_before, 0u);
  ASSERT_LT(done_before, 30u);
  GraphRun second(g, cache());
  EXPECT_EQ(second.status("s"), NodeStatus::Computed);
  auto r = second.exec->results()[second.index("s")];
  EXPECT_GE(r.frames_cached, done_before - 1);  // the frame in flight at the interrupt may be redone
  EXPECT_LE(lines("calls.txt"), 30u + 1);
}

TEST_F(Scheduler, AValueWhoseFolderIsGoneIsRecomputed) {
  // capture.synthesize writes its captures into the cache's work folder and
  // outputs that folder's path; when the folder goes (gc, a hand clean-up)
  // the cached path must not be handed on.
  auto g = dir.write("g.yaml", R"(nodes:
  face: {type: face.procedural, params: {rows: 30}}
  ids: {type: face.subjects, in: {model: face.model}, params: {count: 1}}
  capture: {type: capture.synthesize, in: {model: face.model, identities: ids.identities},
            params: {seconds: 0.2, video_width: 48, video_height: 60}}
  ingest: {type: capture.ingest, in: {captures: capture.captures}}
)");
  fs::path folder;
  {
    GraphRun first(g, cache());
    ASSERT_EQ(first.count(NodeStatus::Failed), 0u);
    folder = value_cast<Path>(first.value("capture", "captures"))->value;
    ASSERT_TRUE(fs::exists(folder / "captures.yaml"));
  }
  EXPECT_GT(DiskCache(cache()).work_folders().size(), 0u);
  fs::remove_all(folder);
  GraphRun second(g, cache(), {}, {"ingest.fps=5"});  // ingest needs the captures again
  EXPECT_EQ(second.status("capture"), NodeStatus::Computed);
  EXPECT_EQ(second.status("ingest"), NodeStatus::Computed);
  EXPECT_TRUE(fs::exists(folder / "captures.yaml"));
  ASSERT_FALSE(second.reporter.warnings.empty());
  EXPECT_NE(second.reporter.warnings[0].find((folder / "captures.yaml").string() + " is gone"), std::string::npos) << second.reporter.warnings[0];
  // gc counts and removes work folders as well as entries.
  DiskCache c(cache());
  EXPECT_GT(c.gc(0).removed, 0u);
  EXPECT_TRUE(c.work_folders().empty());
  EXPECT_EQ(c.total_bytes(), 0u);
  GraphRun third(g, cache(), {}, {"ingest.fps=2"});
  EXPECT_EQ(third.count(NodeStatus::Failed), 0u);
}

// A run's lease keeps what it used through a gc or clear from another
// process's cache object; what no live run holds goes, stale tmp files and
// unheld lock files with it; and once the run's cache is gone, its entries go too.
TEST(CacheLeases, GcAndClearTakeNothingALiveRunHoldsAndEverythingElse) {
  TempDir d;
  const fs::path root = d.path / "c";
  const Key used{7, 1}, unused{7, 2}, frames{7, 3};
  auto run = std::make_unique<DiskCache>(root);
  run->take_lease();
  run->store(used, Scalar(1), "t", "a");
  run->store_frames(frames, Scalar::kType, {Key{7, 4}}, "t", "f");
  DiskCache admin(root);  // `furrow cache` in another shell: no lease
  admin.store(unused, Scalar(2), "t", "b");
  admin.store(Key{7, 4}, Scalar(4), "t", "f");  // the held frame list's frame
  const fs::path live_tmp = root / "tmp" / fmt::format("x.frc.tmp.{}.0", ::getpid()), dead_tmp = root / "tmp" / "y.frc.tmp.999999999.0";
  std::ofstream(live_tmp) << "half";
  std::ofstream(dead_tmp) << "half";
  {
    KeyLock busy(root / "locks", "busy", {});
    { KeyLock done(root / "locks", "done", {}); }
    const CacheSweep gc = admin.gc(0);
    EXPECT_EQ(gc.removed, 1u);  // unused
    EXPECT_EQ(gc.kept, 3u);     // used, the frame list and its frame
    ASSERT_EQ(gc.holders.size(), 1u);
    EXPECT_NE(gc.holders[0].find("pid " + std::to_string(::getpid())), std::string::npos) << gc.holders[0];
    EXPECT_EQ(gc.locks_removed, 1u);
    EXPECT_TRUE(fs::exists(root / "locks" / "busy"));
    EXPECT_FALSE(fs::exists(root / "locks" / "done"));
  }
  EXPECT_TRUE(admin.contains(used));
  EXPECT_TRUE(admin.contains(Key{7, 4}));
  EXPECT_FALSE(admin.contains(unused));
  const CacheSweep clear = admin.clear();
  EXPECT_EQ(clear.kept, 3u);
  EXPECT_TRUE(fs::exists(live_tmp)) << "a live run's write in flight";
  EXPECT_FALSE(fs::exists(dead_tmp)) << "a dead writer's";
  EXPECT_NE(run->load(used), nullptr);
  run.reset();  // the run ends: its lease goes
  const CacheSweep after = admin.clear();
  EXPECT_EQ(after.kept, 0u);
  EXPECT_TRUE(after.holders.empty());
  EXPECT_FALSE(admin.contains(used));
  for (const auto& e : fs::directory_iterator(root / "leases")) EXPECT_NE(e.path().extension(), ".lease") << "a lease outlived its run";
}

// A run that asks for a key while another process's gc sweeps waits for the
// sweep, so what it finds stays: 2 threads (each its own lease and gate
// descriptors) against a gc that runs over and over.
TEST(CacheLeases, AnEntryFoundDuringAGcStaysFound) {
  TempDir d;
  const fs::path root = d.path / "c";
  std::atomic<bool> stop{false};
  std::thread sweeper([&] {
    DiskCache admin(root);
    while (!stop) admin.gc(0);
  });
  DiskCache run(root);
  run.take_lease();
  int found_then_lost = 0;
  for (uint64_t i = 0; i < 150; ++i) {
    const Key k{9, i};
    run.store(k, Scalar(double(i)), "t", "n");
    if (run.contains(k) && !run.load(k)) ++found_then_lost;
  }
  stop = true;
  sweeper.join();
  EXPECT_EQ(found_then_lost, 0);
}

// Where an entry belongs, a folder (a copy gone wrong) is set aside into
// damaged/ and the entry is computed again, never a failed run.
TEST(CacheLeases, AFolderFifoOrLinkWhereAnEntryBelongsIsSetAsideAndTheEntryWritten) {
  TempDir d;
  std::vector<std::string> warnings;
  DiskCache c(d.path / "c", [&](const std::string& m) { warnings.push_back(m); });
  const Key k{5, 5};
  fs::create_directories(c.entry_path(k) / "inside");
  EXPECT_FALSE(c.contains(k));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("set aside"), std::string::npos) << warnings[0];
  c.store(k, Scalar(3), "t", "n");
  ASSERT_NE(c.load(k), nullptr);
  EXPECT_DOUBLE_EQ(value_cast<Scalar>(c.load(k))->value, 3.0);
  EXPECT_FALSE(fs::is_empty(d.path / "c" / "damaged"));
  // the same for a folder that appears between the look and the write
  const Key k2{5, 6};
  fs::create_directories(c.entry_path(k2));
  c.store(k2, Scalar(4), "t", "n");
  EXPECT_NE(c.load(k2), nullptr);
  // A fifo (whose open would block) and a link, even to a sound entry: set
  // aside by a load as by a look, and written again.
  const Key k3{5, 7}, k4{5, 8};
  fs::create_directories(c.entry_path(k3).parent_path());
  ASSERT_EQ(::mkfifo(c.entry_path(k3).c_str(), 0644), 0);
  fs::create_symlink(c.entry_path(k), c.entry_path(k4));
  warnings.clear();
  EXPECT_EQ(c.load(k3), nullptr);
  EXPECT_EQ(c.load(k4), nullptr);
  EXPECT_FALSE(c.contains(k3) || c.contains(k4));
  ASSERT_EQ(warnings.size(), 2u);
  for (const std::string& w : warnings) EXPECT_NE(w.find("set aside"), std::string::npos) << w;
  c.store(k3, Scalar(5), "t", "n"), c.store(k4, Scalar(6), "t", "n");
  EXPECT_DOUBLE_EQ(value_cast<Scalar>(c.load(k3))->value, 5.0);
  EXPECT_DOUBLE_EQ(value_cast<Scalar>(c.load(k4))->value, 6.0);
  EXPECT_DOUBLE_EQ(value_cast<Scalar>(c.load(k))->value, 3.0) << "the link's target is untouched";
}

// Two processes computing one key at once (a cache on a filesystem without
// locks across clients) each write in their own folder; a dead one's is
// removed by the next attempt on its host, a live one's is not.
TEST(AttemptFolder, NamesDifferAndADeadProcesssFolderGoesWithTheNextAttempt) {
  TempDir d;
  const fs::path parent = d.path / "attempts";
  fs::path kept;
  {
    AttemptFolder a(parent, AttemptFolder::OnExit::Remove), b(parent, AttemptFolder::OnExit::Keep);
    EXPECT_NE(a.path(), b.path());
    EXPECT_EQ(a.path().parent_path(), parent);
    EXPECT_TRUE(fs::is_directory(a.path()) && fs::is_directory(b.path()));
    kept = b.path();
    std::ofstream(a.path() / "f") << "x";
  }
  EXPECT_TRUE(fs::exists(kept));  // Keep: this process lives, so it stays
  // a folder a dead process of this host left: its pid from a child that exited
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const fs::path dead = parent / fmt::format("{}-{}-0", host_name(), child), other_host = parent / fmt::format("elsewhere-{}-0", child);
  fs::create_directories(dead / "half"), fs::create_directories(other_host);
  AttemptFolder next(parent, AttemptFolder::OnExit::Remove);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(other_host));  // its process may live, on its machine
  EXPECT_TRUE(fs::exists(kept));
}

TEST(PublishFolder, MovesKeepsTheSameAndReplacesADamagedOne) {
  TempDir d;
  auto make = [&](const std::string& name, const std::string& text) {
    const fs::path f = d.path / name;
    fs::create_directories(f / "sub");
    std::ofstream(f / "a.txt") << text;
    std::ofstream(f / "sub" / "b.bin") << "bytes";
    return f;
  };
  const fs::path final_name = d.path / "captures";
  EXPECT_EQ(publish_folder(make("one", "same"), final_name), Published::Moved);
  EXPECT_FALSE(fs::exists(d.path / "one"));
  // Another writer's equal folder: theirs stays (same inode: a reader in it is undisturbed).
  auto inode = [](const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 ? st.st_ino : ino_t(0);
  };
  const ino_t inode_before = inode(final_name / "a.txt");
  std::ifstream reader(final_name / "a.txt");
  EXPECT_EQ(publish_folder(make("two", "same"), final_name), Published::KeptTheSame);
  EXPECT_FALSE(fs::exists(d.path / "two"));
  EXPECT_EQ(inode(final_name / "a.txt"), inode_before);
  std::string text;
  reader >> text;
  EXPECT_EQ(text, "same");
  // A damaged one (a file changed or gone) is replaced.
  std::ofstream(final_name / "a.txt") << "edited";
  EXPECT_EQ(publish_folder(make("three", "same"), final_name), Published::Replaced);
  EXPECT_TRUE(same_folder_content(final_name, make("four", "same")));
  fs::remove(final_name / "sub" / "b.bin");
  EXPECT_FALSE(same_folder_content(final_name, d.path / "four"));
  EXPECT_EQ(publish_folder(d.path / "four", final_name), Published::Replaced);
  EXPECT_TRUE(fs::exists(final_name / "sub" / "b.bin"));
  size_t left = 0;
  for (auto& e : fs::directory_iterator(d.path)) left += e.path() != final_name;
  EXPECT_EQ(left, 0u) << "nothing but the published folder remains";
}

TEST_F(Scheduler, AForeachOutputStaysOnDiskAndASplitOfItRefersToItsFrames) {
  // Training sets are foreach outputs split into train and test: neither the
  // sequence a consumer gets nor the split's entries may hold the frames.
  auto g = dir.write("g.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 50}}
  n: {type: map.noise, foreach: z, in: {z: r.values}, params: {size: 64, seed: 3}}
  split: {type: seq.split, in: {frames: n.map}, params: {block: 5, test_fraction: 0.2}}
)");
  std::vector<Key> all_frames;
  {
    GraphRun run(g, cache());
    ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
    auto maps = value_cast<Sequence>(run.value("n", "map"));
    ASSERT_EQ(maps->size(), 50u);
    EXPECT_TRUE(maps->references_only(run.cache->root()));
    EXPECT_LT(maps->byte_size(), 50u * 64 * 64 * sizeof(float) / 20);  // keys, not maps
    all_frames = maps->frame_keys();
    auto train = value_cast<Sequence>(run.value("split", "train")), test = value_cast<Sequence>(run.value("split", "test"));
    EXPECT_EQ(train->size() + test->size(), 50u);
    EXPECT_TRUE(train->references_only(run.cache->root()) && test->references_only(run.cache->root()));
    // The split's entry lists keys (16 bytes a frame), it does not copy maps of 16 KiB.
    const auto entry = run.cache->entry_path(run.plan.nodes[run.index("split")].out_keys.at("train"));
    EXPECT_LT(fs::file_size(entry), 2000u);
    // Frames load on demand and are the foreach's own frames, in order.
    std::unordered_set<Key, KeyHash> seen;
    for (const auto& k : train->frame_keys()) seen.insert(k);
    for (const auto& k : test->frame_keys()) seen.insert(k);
    EXPECT_EQ(seen.size(), 50u);
    const auto first_train = train->frame_keys().front();
    const size_t at = size_t(std::find(all_frames.begin(), all_frames.end(), first_train) - all_frames.begin());
    EXPECT_EQ(train->at(0)->content_key(), maps->at(at)->content_key());
    EXPECT_EQ(train->item<FloatMap>(0)->width, 64);
  }
  // A damaged frame (its record in the foreach's pack) makes the sequences
  // misses: the foreach redoes that frame alone and the split is rebuilt.
  const auto packed = furrow::test::packed_frames(cache(), "n");
  ASSERT_EQ(packed.size(), 50u);
  const auto seventh = std::find_if(packed.begin(), packed.end(), [&](const auto& r) { return r.key == all_frames[7]; });
  ASSERT_NE(seventh, packed.end());
  furrow::test::damage_packed(seventh->at);
  GraphRun again(g, cache(), {}, {"split.seed=2"});
  ASSERT_EQ(again.count(NodeStatus::Failed), 0u);
  EXPECT_EQ(again.exec->results()[again.index("n")].frames_cached, 49u);
  auto maps = value_cast<Sequence>(again.value("n", "map"));
  EXPECT_EQ(maps->frame_keys(), all_frames);
  auto train = value_cast<Sequence>(again.value("split", "train")), test = value_cast<Sequence>(again.value("split", "test"));
  EXPECT_EQ(train->size() + test->size(), 50u);
  for (size_t i = 0; i < train->size(); ++i) EXPECT_EQ(train->item<FloatMap>(i)->height, 64);
}

TEST_F(Scheduler, ANodeThatAppendsFramesOutputsASequenceThatRefersToThem) {
  auto g = dir.write("g.yaml", R"(nodes:
  up: {type: test.count_up, params: {count: 30}}
  sq: {type: test.square, foreach: x, in: {x: up.values}}
  len: {type: seq.length, in: {frames: up.values}}
)");
  {
    GraphRun run(g, cache());
    ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
    auto up = value_cast<Sequence>(run.value("up", "values"));
    ASSERT_EQ(up->size(), 30u);
    EXPECT_TRUE(up->references_only(run.cache->root()));  // each frame went to the cache as it came
    auto sq = value_cast<Sequence>(run.value("sq", "y"));
    for (size_t i = 0; i < 30; ++i) EXPECT_DOUBLE_EQ(value_cast<Scalar>(sq->at(i))->value, double(i * i));
    EXPECT_EQ(value_cast<Int>(run.value("len", "count"))->value, 30);
  }
  GraphRun again(g, cache());  // read back from the cache as the same sequence
  EXPECT_EQ(again.status("up"), NodeStatus::Cached);
  EXPECT_DOUBLE_EQ(value_cast<Scalar>(value_cast<Sequence>(again.value("up", "values"))->at(29))->value, 29.0);
  // A node that fails halfway leaves no output entry behind (its frames may stay, unlisted).
  GraphRun failing(g, cache(), {}, {"up.fail_after=12"});
  EXPECT_EQ(failing.status("up"), NodeStatus::Failed);
  EXPECT_NE(failing.exec->results()[failing.index("up")].error.find("failing as asked"), std::string::npos);
  EXPECT_FALSE(failing.cache->contains(failing.plan.nodes[failing.index("up")].out_keys.at("values")));
}
