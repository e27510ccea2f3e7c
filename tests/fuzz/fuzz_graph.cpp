// libFuzzer target: the YAML graph loader (graph/load/graph_def.h) and the plan,
// on any bytes as the top graph file. Two node types of its own stand in for
// the stages: between them every param kind, optional and sequence inputs,
// and several outputs, so vars, includes, sweeps, foreach and the checks of
// every value reach real specs. lib/sub.yaml is there to include.
#include <fstream>
#include <stdexcept>

#include "fuzz_input_file.h"
#include "graph/load/graph_def.h"
#include "graph/run/plan.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/sequence.h"

namespace furrow::fuzz {

class EveryParam final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("fz.every", "1", "every kind of param")
        .input("x", "scalar", "a number", true)
        .input("xs", "seq<scalar>", "numbers", true)
        .output("y", "scalar", "a number")
        .output("ys", "seq<scalar>", "numbers")
        .param_bool("flag", false, "a bool")
        .param_int("count", 3, "an int", 0, 1000)
        .param_float("gain", 1.0, "a float", -10, 10)
        .param_string("label", "", "a string")
        .param_choice("mode", "a", {"a", "b", ""}, "a choice")
        .param_path("file", std::string(), "a path (its content not hashed here)", false)
        .param_floats("weights", {1, 2}, "floats")
        .param_strings("names", {"p"}, "strings")
        .param_choices("stats", {"mean"}, {"mean", "max"}, "choices");
  }
  void compute(ComputeContext&) const override {}
};
FURROW_NODE(EveryParam);

class Source final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("fz.source", "1", "a sequence").output("values", "seq<scalar>", "numbers").param_int("count", 2, "frames", 0, 100);
  }
  void compute(ComputeContext&) const override {}
};
FURROW_NODE(Source);

}  // namespace furrow::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The registry may have taken this program's FURROW_NODE lines already
  // (it registers the module that creates it); register them only if not.
  if (!furrow::Registry::global().find_node("fz.every")) furrow::register_this_module(furrow::Registry::global());
  const auto lib = furrow::fuzz::scratch() / "lib";
  std::filesystem::create_directories(lib);
  std::ofstream(lib / "sub.yaml") << "vars:\n  n: 2\nnodes:\n  s: {type: fz.source, params: {count: \"${n}\"}}\noutputs:\n  values: s.values\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = furrow::fuzz::as_file(data, size, "graph.yaml");
  try {
    const furrow::GraphDef g = furrow::load_graph(file.string(), {});
    (void)furrow::make_plan(g);
  } catch (const std::exception&) {
  }
  return 0;
}
