// Node types that exist to exercise the engine: a slow node that honours
// cancellation, a node that throws, and a per-frame square that records how
// often it ran (in a file named by a param, so separate processes can count),
// a node that appends its output a frame at a time, and a per-frame node
// with a per-run setup.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "graph/api/plugin.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/sequence.h"

namespace furrow {

namespace {
void record_call(const std::string& file, const std::string& what) {
  if (file.empty()) return;
  int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  std::string line = what + "\n";
  ssize_t n = ::write(fd, line.data(), line.size());  // one write: atomic with O_APPEND
  (void)n;
  ::close(fd);
}
}  // namespace

class SleepNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("test.sleep", "1", "Waits `seconds` (checking cancellation every 10 ms), then passes x + 1.")
        .input("x", "scalar", "a number", true)
        .output("y", "scalar", "x + 1")
        .param_float("seconds", 0.1, "how long to take", 0, 3600)
        .param_string("log", "", "file to append a line to on each call");
  }
  void compute(ComputeContext& ctx) const override {
    record_call(ctx.params().get_string("log"), ctx.node_id());
    auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(ctx.params().get_float("seconds"));
    while (std::chrono::steady_clock::now() < until) {
      ctx.check_cancelled();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    auto x = ctx.in<Scalar>("x");
    ctx.out("y", std::make_shared<Scalar>((x ? x->value : 0) + 1));
  }
};
FURROW_NODE(SleepNode);

class FailNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("test.fail", "1", "Throws (optionally only on one frame).")
        .input("x", "scalar", "a number", true)
        .output("y", "scalar", "never produced when it throws")
        .param_int("frame", -1, "throw only on this frame; -1 always", -1, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    auto f = ctx.params().get_int("frame");
    if (f < 0 || (ctx.frame() && int64_t(*ctx.frame()) == f)) throw std::runtime_error("deliberate failure");
    auto x = ctx.in<Scalar>("x");
    ctx.out("y", std::make_shared<Scalar>(x ? x->value : 0));
  }
};
FURROW_NODE(FailNode);

class SquareNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("test.square", "1", "y = x * x + offset, burning `work` iterations of CPU; logs each call.")
        .input("x", "scalar", "a number")
        .output("y", "scalar", "x squared plus offset")
        .param_float("offset", 0, "added to the square")
        .param_int("work", 0, "busy-loop iterations (CPU-bound benchmarks)", 0, 1e12)
        .param_string("log", "", "file to append a line to on each call");
  }
  void compute(ComputeContext& ctx) const override {
    record_call(ctx.params().get_string("log"), ctx.node_id());
    double x = ctx.in<Scalar>("x")->value;
    volatile double acc = 0;
    for (int64_t i = 0, n = ctx.params().get_int("work"); i < n; ++i) acc = acc + 1e-9 * double(i % 7);
    ctx.out("y", std::make_shared<Scalar>(x * x + ctx.params().get_float("offset") + acc * 0));
  }
};
FURROW_NODE(SquareNode);

// Reads all of a sequence before it answers, and says so
// (NodeSpec::holds_whole_sequence): the sum of its frames.
class SumAllNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("test.sum_all", "1", "The sum of a sequence's numbers, all of them held at once.")
        .input("values", "seq<scalar>", "the numbers")
        .holds_whole_sequence("values", "they are summed together")
        .output("sum", "scalar", "their sum");
  }
  void compute(ComputeContext& ctx) const override {
    auto seq = ctx.in<Sequence>("values");
    std::vector<ValuePtr> held;
    for (size_t i = 0; i < seq->size(); ++i) held.push_back(seq->at(i));
    double sum = 0;
    for (auto& v : held) sum += value_cast<Scalar>(v)->value;
    ctx.out("sum", std::make_shared<Scalar>(sum));
  }
};
FURROW_NODE(SumAllNode);

// Appends its output a frame at a time (ComputeContext::append_frame),
// optionally failing after `fail_after` frames.
class CountUpNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("test.count_up", "1", "Frames 0, 1, ..., count − 1 (scalars), appended one at a time.")
        .output("values", "seq<scalar>", "the numbers")
        .param_int("count", 10, "frames", 0, 1e9)
        .param_int("fail_after", -1, "throw after appending this many frames (-1: never)", -1, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    const int64_t n = ctx.params().get_int("count"), fail = ctx.params().get_int("fail_after");
    for (int64_t i = 0; i < n; ++i) {
      if (i == fail) throw std::runtime_error("failing as asked");
      ctx.append_frame("values", std::make_shared<Scalar>(double(i)));
    }
  }
};
FURROW_NODE(CountUpNode);

// y = a·x + b per frame, with a·… "factorized" once per run in setup()
// (Node::setup): the setup reads the shared input a, never the iterated x,
// and logs each build.
class AffineNode final : public Node {
  struct Factor : FrameSetup {
    double a = 0;
  };

 public:
  static NodeSpec describe() {
    return NodeSpec("test.affine", "1", "y = a·x + b for each frame x; a taken once per run (setup); logs each setup.")
        .input("a", "scalar", "the factor every frame shares")
        .input("x", "scalar", "a number (iterated)")
        .output("y", "scalar", "a·x + b")
        .param_float("b", 0, "added")
        .param_string("log", "", "file to append a line to on each setup");
  }
  std::unique_ptr<const FrameSetup> setup(ComputeContext& ctx) const override {
    if (ctx.has_input("x")) throw std::logic_error("the iterated port must be unset in setup");
    record_call(ctx.params().get_string("log"), "setup " + ctx.node_id());
    auto f = std::make_unique<Factor>();
    f->a = ctx.in<Scalar>("a")->value;
    return f;
  }
  void compute(ComputeContext& ctx) const override {
    const double a = ctx.setup<Factor>().a;
    ctx.out("y", std::make_shared<Scalar>(a * ctx.in<Scalar>("x")->value + ctx.params().get_float("b")));
  }
};
FURROW_NODE(AffineNode);

}  // namespace furrow

FURROW_PLUGIN("test_nodes", "Engine test nodes: sleep, fail, square, count_up, affine")
