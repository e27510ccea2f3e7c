// The engine on its own: the loader, planner, cache and scheduler with the
// test node types (tests/plugins/test_nodes.cpp, a plugin that links the
// engine alone) and none of the domain stages, so that the engine's suite
// builds and runs without them (this binary links libfurrow_graph only;
// tests/CMakeLists.txt checks its dynamic dependencies).
#include <gtest/gtest.h>

#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::GraphRun;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

class Engine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::load_test_nodes(); }
  TempDir dir;
  fs::path cache() const { return dir.path / "cache"; }
};

// count_up gives 0..5, square adds 0.5 to each square, sum_all adds them: 55 + 3.
const char* kSquares = R"(nodes:
  numbers: {type: test.count_up, params: {count: 6}}
  squares: {type: test.square, foreach: x, in: {x: numbers.values}, params: {offset: 0.5}}
  total: {type: test.sum_all, in: {values: squares.y}}
)";

}  // namespace

TEST_F(Engine, NoDomainStageIsRegisteredOnlyTheEnginesTypesAndTheTestNodes) {
  for (const NodeType* t : Registry::global().nodes()) EXPECT_EQ(t->spec.type().rfind("test.", 0), 0u) << t->spec.type();
  EXPECT_NE(Registry::global().find_node("test.square"), nullptr);
  EXPECT_TRUE(Registry::global().has_value_type("scalar"));
}

TEST_F(Engine, AForeachChainComputesOnceAndASecondRunFindsEverythingCached) {
  const auto g = dir.write("g.yaml", kSquares);
  GraphRun first(g, cache());
  EXPECT_EQ(value_cast<Scalar>(first.value("total", "sum"))->value, 55 + 6 * 0.5);
  EXPECT_EQ(first.count(NodeStatus::Computed), 3u);
  GraphRun second(g, cache());
  EXPECT_EQ(second.count(NodeStatus::Cached), 3u);
  EXPECT_EQ(value_cast<Scalar>(second.value("total", "sum"))->value, 55 + 6 * 0.5);
}

TEST_F(Engine, AParamChangedRecomputesItsNodeAndWhatIsBelowItAlone) {
  GraphRun(dir.write("g.yaml", kSquares), cache());
  GraphRun changed(dir.write("g.yaml", kSquares), cache(), {}, {"squares.offset=1"});
  EXPECT_EQ(changed.status("numbers"), NodeStatus::Cached);
  EXPECT_EQ(changed.status("squares"), NodeStatus::Computed);
  EXPECT_EQ(changed.status("total"), NodeStatus::Computed);
  EXPECT_EQ(value_cast<Scalar>(changed.value("total", "sum"))->value, 55 + 6 * 1.0);
}

TEST_F(Engine, AFailingFrameFailsItsNodeNamingTheFrameAndSkipsWhatIsBelow) {
  RunOptions o;
  o.keep_going = true;
  GraphRun run(dir.write("g.yaml", R"(nodes:
  numbers: {type: test.count_up, params: {count: 4}}
  broken: {type: test.fail, foreach: x, in: {x: numbers.values}, params: {frame: 2}}
  total: {type: test.sum_all, in: {values: broken.y}}
  other: {type: test.square, foreach: x, in: {x: numbers.values}}
)"), cache(), o);
  EXPECT_EQ(run.status("broken"), NodeStatus::Failed);
  EXPECT_NE(run.exec->results()[run.index("broken")].error.find("frame 2"), std::string::npos)
      << run.exec->results()[run.index("broken")].error;
  EXPECT_EQ(run.status("total"), NodeStatus::Skipped);
  EXPECT_EQ(run.status("other"), NodeStatus::Computed);  // keep going: the independent branch finishes
}

// Typed port handles (graph/api/ports.h): a handle declares the type name its
// value class registers (Scalar::kType is what the registry knows), a
// sequence handle seq<T>, an OptionalIn an optional input; declared through
// handles, a spec is the one the string form declares.
TEST_F(Engine, APortHandleDeclaresTheTypeItsValueClassRegisters) {
  static constexpr In<Scalar> kX{"x"};
  static constexpr OptionalIn<Seq<Matrix>> kFrames{"frames"};
  static constexpr In<Seq<AnyValue>> kLike{"like"};
  static constexpr Out<Table> kTable{"table"};
  NodeSpec typed("test.typed", "1", "");
  typed.input(kX, "a number").input(kFrames, "matrices").input(kLike, "anything").output(kTable, "rows");
  NodeSpec named("test.typed", "1", "");
  named.input("x", "scalar", "a number")
      .input("frames", "seq<matrix>", "matrices", true)
      .input("like", "seq<any>", "anything")
      .output("table", "table", "rows");
  ASSERT_EQ(typed.inputs().size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(typed.inputs()[i].name, named.inputs()[i].name);
    EXPECT_EQ(typed.inputs()[i].type, named.inputs()[i].type);
    EXPECT_EQ(typed.inputs()[i].optional, named.inputs()[i].optional);
  }
  EXPECT_EQ(typed.outputs()[0].type, "table");
  for (const char* t : {Scalar::kType, Matrix::kType, Table::kType}) EXPECT_TRUE(Registry::global().has_value_type(t)) << t;
  EXPECT_EQ(Scalar().type_name(), Scalar::kType);
}

// A param filled by a var left null takes the node's own default, so a
// graph's knob can pass a default through without writing it a second time;
// setting the var gives the param its value. A null written in the node
// itself is an error (a value left out), as the invalid-graph corpus checks.
TEST_F(Engine, AVarLeftNullPassesTheNodesDefaultThrough) {
  const fs::path file = dir.write("g.yaml", R"(vars:
  offset: ~
nodes:
  numbers: {type: test.count_up, params: {count: 6}}
  squares: {type: test.square, foreach: x, in: {x: numbers.values}, params: {offset: "${offset}"}}
  total: {type: test.sum_all, in: {values: squares.y}}
)");
  GraphRun defaulted(file, cache());
  EXPECT_EQ(value_cast<Scalar>(defaulted.value("total", "sum"))->value, 55);  // test.square's offset defaults to 0
  EXPECT_EQ(defaulted.plan.nodes[defaulted.index("squares")].def->params.get_float("offset"), 0);
  GraphRun set(file, dir.path / "cache2", {}, {"offset=0.5"});
  EXPECT_EQ(value_cast<Scalar>(set.value("total", "sum"))->value, 55 + 6 * 0.5);
}
