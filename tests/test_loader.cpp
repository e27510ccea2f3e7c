// Graph files: vars, include, sweep, --set, and every validation error class
// reported with its file:line:column, all at once.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <sstream>

#include "graph/run/dot_views.h"
#include "graph/api/param_binding.h"
#include "graph/run/plan.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::TempDir;

namespace {
class Loader : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { test::load_all_nodes(); }
  TempDir dir;

  // Loads `text`; returns the diagnostics (empty when the graph is valid).
  std::vector<Diagnostic> errors(const std::string& text, std::vector<std::string> sets = {}) {
    auto f = dir.write("g.yaml", text);
    try {
      LoadOptions o;
      o.sets = std::move(sets);
      load_graph(f.string(), o);
      return {};
    } catch (const GraphError& e) {
      return e.diags.items();
    }
  }
  static bool has(const std::vector<Diagnostic>& ds, int line, const std::string& fragment) {
    for (auto& d : ds)
      if (d.loc.line == line && d.message.find(fragment) != std::string::npos) return true;
    std::string all;
    for (auto& d : ds) all += d.loc.str() + ": " + d.message + "\n";
    ADD_FAILURE() << "no error at line " << line << " containing '" << fragment << "' in:\n" << all;
    return false;
  }
};
}  // namespace

TEST_F(Loader, ValidGraphResolvesVarsTypesAndDefaults) {
  auto f = dir.write("g.yaml", R"(vars:
  n: 5
  name: "frames_${n}"
nodes:
  r: {type: seq.range, params: {count: "${n}", step: 0.5}}
  cut: {type: seq.slice, in: {frames: r.values}, params: {stop: 3}}
outputs:
  "${name}": cut.frames
)");
  GraphDef g = load_graph(f.string());
  ASSERT_EQ(g.variants.size(), 1u);
  const auto& v = g.variants[0];
  EXPECT_EQ(v.nodes.at("r").params.get_int("count"), 5);               // "${n}" keeps its number type
  EXPECT_EQ(v.nodes.at("r").params.get_float("start"), 0.0);           // default filled in
  EXPECT_EQ(v.nodes.at("cut").inputs.at("frames").node, "r");
  ASSERT_EQ(v.outputs.size(), 1u);
  EXPECT_EQ(v.outputs[0].name, "${name}");
  EXPECT_EQ(v.vars.at("name"), "frames_5");
}

TEST_F(Loader, UnknownNodeTypeNamesLineAndSuggests) {
  auto ds = errors("nodes:\n  a: {type: seq.range}\n  b: {type: seq.rnage}\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_TRUE(has(ds, 3, "unknown node type 'seq.rnage' (did you mean 'seq.range'?)"));
  EXPECT_NE(ds[0].loc.file.find("g.yaml"), std::string::npos);
}

// One check for every mapping's keys: the top level, a node, an include,
// an output and a sweep each name the stray key, its line and the key meant.
TEST_F(Loader, AStrayKeyAnywhereIsNamedWithTheKeyMeant) {
  dir.write("piece.yaml", "nodes:\n  r: {type: seq.range}\n");
  auto ds = errors(R"(nodse: {}
include:
  p: {fiel: piece.yaml}
nodes:
  a: {type: seq.range, parms: {count: 2}}
outputs:
  o: {from: a.values, flie: o}
sweep:
  gird: {}
)");
  EXPECT_TRUE(has(ds, 1, "top level: unknown key 'nodse' (did you mean 'nodes'?)"));
  EXPECT_TRUE(has(ds, 3, "include 'p': unknown key 'fiel' (did you mean 'file'?)"));
  EXPECT_TRUE(has(ds, 5, "node 'a': unknown key 'parms' (did you mean 'params'?)"));
  EXPECT_TRUE(has(ds, 7, "output 'o': unknown key 'flie' (did you mean 'file'?)"));
  EXPECT_TRUE(has(ds, 9, "sweep: unknown key 'gird' (did you mean 'grid'?)"));
}

// A required path that a var left empty is an error at validation, naming
// the node and param, rather than "unknown mesh format ''" at run time.
TEST_F(Loader, ARequiredPathLeftEmptyIsAnError) {
  auto ds = errors(R"(vars:
  file: !path ""
nodes:
  load: {type: mesh.load, params: {file: "${file}"}}
)");
  EXPECT_TRUE(has(ds, 4, "node 'load': param 'file' is required and empty"));
  EXPECT_TRUE(errors(R"(nodes:
  load: {type: mesh.load, params: {file: m.obj}}
)").empty());
}

TEST_F(Loader, UnknownPortAndUnknownNode) {
  auto ds = errors(R"(nodes:
  r: {type: seq.range}
  s: {type: seq.slice, in: {frame: r.values}}
  t: {type: seq.slice, in: {frames: q.values}}
  u: {type: seq.slice, in: {frames: r.vals}}
)");
  EXPECT_TRUE(has(ds, 3, "no input port 'frame' (did you mean 'frames'?)"));
  EXPECT_TRUE(has(ds, 3, "required input 'frames'"));
  EXPECT_TRUE(has(ds, 4, "no node 'q'"));
  EXPECT_TRUE(has(ds, 5, "has no output 'vals' (did you mean 'values'?)"));
}

TEST_F(Loader, ParamErrors) {
  auto ds = errors(R"(nodes:
  a: {type: seq.range, params: {count: many}}
  b: {type: seq.range, params: {count: -4}}
  c: {type: seq.range, params: {cuont: 3}}
  d: {type: map.noise, params: {size: 2.5}}
  e: {type: map.blur, params: {sigma: .nan}}
  f: {type: seq.range, params: {step: -.inf}}
)");
  EXPECT_TRUE(has(ds, 2, "param 'count' expects an integer, got 'many'"));
  EXPECT_TRUE(has(ds, 6, "nan is not a finite number"));  // NaN passed every range check
  EXPECT_TRUE(has(ds, 7, "-inf is not a finite number"));
  EXPECT_TRUE(has(ds, 3, "-4 is below the minimum 0"));
  EXPECT_TRUE(has(ds, 4, "unknown param 'cuont' (did you mean 'count'?)"));
  EXPECT_TRUE(has(ds, 5, "param 'size' expects an integer"));
}

TEST_F(Loader, TypeMismatchOnEdge) {
  auto ds = errors(R"(nodes:
  noise: {type: map.noise}
  cut: {type: seq.slice, in: {frames: noise.map}}
  g: {type: metrics.gather, in: {frames: cut.frames}}
)");
  EXPECT_TRUE(has(ds, 3, "expects seq<any>, but noise.map gives float_map"));
}

TEST_F(Loader, ForeachWrapsTypes) {
  EXPECT_TRUE(errors(R"(nodes:
  t: {type: seq.range}
  n: {type: map.noise, foreach: z, in: {z: t.values}}
  s: {type: map.stats, foreach: map, in: {map: n.map}}
  g: {type: metrics.gather, in: {frames: s.metrics}}
)").empty());
  auto ds = errors(R"(nodes:
  t: {type: seq.range}
  n: {type: map.noise, in: {z: t.values}}
  m: {type: map.noise, foreach: zz, in: {z: t.values}}
)");
  EXPECT_TRUE(has(ds, 3, "expects scalar, but t.values gives seq<scalar>"));
  EXPECT_TRUE(has(ds, 4, "foreach names no input 'zz'"));
}

TEST_F(Loader, CycleIsPrinted) {
  auto ds = errors(R"(nodes:
  a: {type: test.sleep, in: {x: c.y}}
  b: {type: test.sleep, in: {x: a.y}}
  c: {type: test.sleep, in: {x: b.y}}
)");
  ASSERT_FALSE(ds.empty());
  bool found = false;
  for (auto& d : ds)
    if (d.message.find("cycle:") != std::string::npos) {
      found = true;
      bool rotation = d.message.find("a -> b -> c -> a") != std::string::npos ||
                      d.message.find("b -> c -> a -> b") != std::string::npos ||
                      d.message.find("c -> a -> b -> c") != std::string::npos;
      EXPECT_TRUE(rotation) << d.message;
    }
  EXPECT_TRUE(found);
}

// Generated graphs can be long: the checks and the plan walk with their own
// stacks (recursion overflowed the thread's stack at 15000 nodes, SIGSEGV),
// and a 40000-node cycle is reported, not followed down.
TEST_F(Loader, ChainsOfTensOfThousandsOfNodesLoadAndTheirCyclesAreFound) {
  std::string chain = "nodes:\n  n0: {type: map.noise, params: {size: 8}}\n";
  for (int i = 1; i < 30000; ++i) chain += fmt::format("  n{}: {{type: map.blur, in: {{map: n{}.map}}}}\n", i, i - 1);
  const GraphDef g = load_graph(dir.write("chain.yaml", chain).string());
  const Plan plan = make_plan(g);
  ASSERT_EQ(plan.nodes.size(), 30000u);
  EXPECT_EQ(plan.nodes.front().id, "n0");  // upstream first
  EXPECT_EQ(plan.nodes.back().id, "n29999");
  std::string cycle = "nodes:\n";
  for (int i = 0; i < 40000; ++i) cycle += fmt::format("  n{}: {{type: map.blur, in: {{map: n{}.map}}}}\n", i, (i + 39999) % 40000);
  const auto e = errors(cycle);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].message.rfind("cycle: ", 0), 0u);
  EXPECT_NE(e[0].message.find("n39999 -> n0"), std::string::npos);
}

// A YAML alias bomb (each list 10 aliases of the one before) is refused
// before anything expands it; it took minutes at five levels.
TEST_F(Loader, AnAliasBombIsRefusedAtOnce) {
  std::string bomb = "vars:\n  a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'h'; ++c) {
    bomb += fmt::format("  {}: &{} [", c, c);
    for (int k = 0; k < 10; ++k) bomb += fmt::format("{}*{}", k ? ", " : "", char(c - 1));
    bomb += "]\n";
  }
  bomb += "nodes:\n  n: {type: map.noise}\n";
  EXPECT_TRUE(has(errors(bomb), 1, "expands to more than 20000 YAML nodes"));
}

TEST_F(Loader, UnresolvedVarAndMissingInclude) {
  auto ds = errors(R"(vars: {n: 3}
include:
  sub: {file: nowhere.yaml}
nodes:
  r: {type: seq.range, params: {count: "${m}"}}
)");
  EXPECT_TRUE(has(ds, 3, "nowhere.yaml' not found"));
  EXPECT_TRUE(has(ds, 5, "unresolved variable '${m}'"));
}

TEST_F(Loader, AllErrorsReportedAtOnce) {
  auto ds = errors(R"(nodes:
  a: {type: nosuch}
  b: {type: seq.range, params: {count: x}}
  c: {type: seq.slice}
  d: {type: seq.range, bogus: 1}
)");
  EXPECT_EQ(ds.size(), 4u);
}

TEST_F(Loader, YamlSyntaxErrorHasLine) {
  auto ds = errors("nodes:\n  a: {type: seq.range\n  b: [\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_GT(ds[0].loc.line, 0);
  EXPECT_NE(ds[0].message.find("YAML syntax"), std::string::npos);
}

TEST_F(Loader, IncludePrefixesNodesAndTakesVarsAndConnections) {
  dir.write("lib/sub.yaml", R"(vars: {count: 2}
nodes:
  r: {type: seq.range, params: {count: "${count}"}}
  cut: {type: seq.slice, params: {stop: 1}}
outputs: {values: r.values, cut: cut.frames}
)");
  auto f = dir.write("g.yaml", R"(vars: {k: 7}
include:
  sub:
    file: lib/sub.yaml
    vars: {count: "${k}"}
    in: {cut.frames: sub.values}
nodes:
  len: {type: seq.length, in: {frames: sub.cut}}
)");
  GraphDef g = load_graph(f.string());
  const auto& v = g.variants[0];
  EXPECT_EQ(v.nodes.at("sub/r").params.get_int("count"), 7);
  EXPECT_EQ(v.nodes.at("sub/cut").inputs.at("frames").node, "sub/r");
  EXPECT_EQ(v.nodes.at("len").inputs.at("frames").node, "sub/cut");
  // By the included node's id instead of its interface: an error that names the way in.
  const auto e = errors("include:\n  sub: {file: lib/sub.yaml, in: {cut.frames: sub.values}}\nnodes:\n"
                        "  len: {type: seq.length, in: {frames: sub/cut.frames}}\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].message.find("past its interface: connect to sub.<output> (its outputs: cut, values)"), std::string::npos) << e[0].message;
}

// An included file's var takes the include's setting, else the var of that
// name from the files above (through every level), else its own default;
// --set on the top var reaches all of them.
TEST_F(Loader, IncludedFilesInheritTheIncludersVarsOfTheSameName) {
  dir.write("lib/leaf.yaml", R"(vars: {count: 2, step: 1, start: 0}
nodes:
  r: {type: seq.range, params: {count: "${count}", step: "${step}", start: "${start}"}}
)");
  dir.write("lib/middle.yaml", R"(vars: {count: 3, step: 5}
include:
  leaf: leaf.yaml
  pinned: {file: leaf.yaml, vars: {count: 9}}
)");
  auto f = dir.write("g.yaml", R"(vars: {count: 4, start: 100}
include:
  mid: lib/middle.yaml
  direct: lib/leaf.yaml
)");
  GraphDef g = load_graph(f.string());
  const auto& v = g.variants[0];
  EXPECT_EQ(v.nodes.at("mid/leaf/r").params.get_int("count"), 4);      // the top's, through middle (which declares it)
  EXPECT_EQ(v.nodes.at("mid/leaf/r").params.get_float("step"), 5);     // middle's own
  EXPECT_EQ(v.nodes.at("mid/leaf/r").params.get_float("start"), 100);  // through middle, which does not declare it
  EXPECT_EQ(v.nodes.at("mid/pinned/r").params.get_int("count"), 9);    // the include's setting wins
  EXPECT_EQ(v.nodes.at("direct/r").params.get_float("start"), 100);    // the top's
  LoadOptions o;
  o.sets = {"count=6"};
  GraphDef h = load_graph(f.string(), o);
  EXPECT_EQ(h.variants[0].nodes.at("mid/leaf/r").params.get_int("count"), 6);
  EXPECT_EQ(h.variants[0].nodes.at("direct/r").params.get_int("count"), 6);
  EXPECT_EQ(h.variants[0].nodes.at("mid/pinned/r").params.get_int("count"), 9);
}

// A var declared `!path` is relative to the file that wrote its value, not to
// the file that uses it: the top graph says ../data/m.obj once, and a piece
// two folders down loads that file.
TEST_F(Loader, PathVarsAreRelativeToTheFileThatWritesThem) {
  dir.write("data/m.obj", "v 0 0 0\n");
  dir.write("graphs/lib/piece.yaml", R"(vars:
  file: !path ""   # from the including graph
nodes:
  load: {type: mesh.load, params: {file: "${file}"}}
)");
  auto f = dir.write("graphs/top.yaml", R"(vars:
  file: !path ../data/m.obj
include:
  inherited: lib/piece.yaml
  given: {file: lib/piece.yaml, vars: {file: ../data/m.obj}}
)");
  GraphDef g = load_graph(f.string());
  const std::string want = std::filesystem::weakly_canonical(dir.path / "data" / "m.obj").string();
  EXPECT_EQ(g.variants[0].nodes.at("inherited/load").params.get_string("file"), want);
  EXPECT_EQ(g.variants[0].nodes.at("given/load").params.get_string("file"), want);
}

// An included file's outputs: are its interface: a port, a node (its ports)
// or an include of its own (its interface), reached as include.name...
TEST_F(Loader, IncludesAreConnectedThroughTheirDeclaredOutputs) {
  dir.write("inner.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 3}}
outputs:
  values: r.values
)");
  dir.write("middle.yaml", R"(include:
  source: inner.yaml
nodes:
  split: {type: seq.split, in: {frames: source.values}}
outputs:
  values: source.values
  split: split
  train: split.train
)");
  auto f = dir.write("top.yaml", R"(include:
  m: middle.yaml
nodes:
  a: {type: seq.slice, in: {frames: m.train}}
  b: {type: seq.slice, in: {frames: m.split.test}}
  c: {type: seq.slice, in: {frames: m.values}}
outputs:
  test: m.split.test
)");
  const GraphDef g = load_graph(f.string());  // kept: v refers into it
  const Variant& v = g.variants[0];
  EXPECT_EQ(v.nodes.at("m/split").inputs.at("frames").str(), "m/source/r.values");
  EXPECT_EQ(v.nodes.at("a").inputs.at("frames").str(), "m/split.train");
  EXPECT_EQ(v.nodes.at("b").inputs.at("frames").str(), "m/split.test");
  EXPECT_EQ(v.nodes.at("c").inputs.at("frames").str(), "m/source/r.values");
  EXPECT_EQ(v.outputs.at(0).from.str(), "m/split.test");

  auto ds = errors(R"(include:
  m: middle.yaml
  bare: {file: inner.yaml}
nodes:
  a: {type: seq.slice, in: {frames: m.trian}}
  b: {type: seq.slice, in: {frames: m.train.more}}
  bare: {type: seq.range}
)");
  EXPECT_TRUE(has(ds, 5, "include 'm' has no output 'trian' (did you mean 'train'?) (its outputs: split, train, values)"));
  EXPECT_TRUE(has(ds, 6, "is a port, and a port ends a reference"));
  EXPECT_TRUE(has(ds, 7, "node 'bare' has the name of an include"));

  // An entry that passes an include through whole would let references
  // reach past that include's interface (m.source.values): refused where it
  // is written, with the entries to name instead, used or not.
  dir.write("whole.yaml", "include:\n  source: inner.yaml\noutputs:\n  source: source\n");
  ds = errors("include:\n  w: whole.yaml\n");
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_NE(ds[0].loc.file.find("whole.yaml"), std::string::npos);
  EXPECT_EQ(ds[0].loc.line, 4);
  EXPECT_EQ(ds[0].message,
            "output 'source' passes include 'source' through whole: name each entry its users need, as "
            "'source_<entry>: source.<entry>' (its outputs: values)");
  ds = errors("include:\n  source: inner.yaml\noutputs:\n  all: {from: source, export: false}\n");
  EXPECT_TRUE(has(ds, 4, "output 'all' passes include 'source' through whole"));
}

// An optional entry relays what only some of the files a var chooses
// provide: present where the chosen file has it, absent (and an error that
// names the file where something connects to it) where not; anything else
// about it is checked as any entry is.
TEST_F(Loader, AnOptionalEntryIsThereWhereTheChosenFileHasIt) {
  dir.write("rich.yaml", "nodes:\n  r: {type: seq.range}\n  t: {type: seq.range}\noutputs: {values: r.values, truth: t.values}\n");
  dir.write("plain.yaml", "nodes:\n  r: {type: seq.range}\noutputs: {values: r.values}\n");
  dir.write("wrap.yaml", R"(vars: {kind: rich}
include:
  inner: "${kind}.yaml"
outputs:
  values: inner.values
  truth: {from: inner.truth, optional: true}
)");
  const std::string top = "include:\n  w: wrap.yaml\nnodes:\n  a: {type: seq.slice, in: {frames: w.truth}}\n";
  auto f = dir.write("top.yaml", top);
  const GraphDef g = load_graph(f.string());
  EXPECT_EQ(g.variants[0].nodes.at("a").inputs.at("frames").str(), "w/inner/t.values");
  auto ds = errors("vars: {kind: plain}\n" + top);
  ASSERT_EQ(ds.size(), 1u);
  EXPECT_EQ(ds[0].loc.line, 5);
  EXPECT_NE(ds[0].message.find("'w.truth': output 'truth' of include 'w' is optional, and absent here: plain.yaml (include "
                               "'inner') has no output 'truth'"),
            std::string::npos)
      << ds[0].message;
  EXPECT_TRUE(errors("vars: {kind: plain}\ninclude:\n  w: wrap.yaml\n").empty());  // nothing connects to it: fine
  // optional: names an include's entry, and is true or false.
  dir.write("wrap.yaml",
            "include:\n  inner: rich.yaml\nnodes:\n  n: {type: seq.range}\noutputs:\n"
            "  own: {from: n.values, optional: true}\n  odd: {from: inner.truth, optional: perhaps}\n");
  ds = errors("include:\n  w: wrap.yaml\n");
  EXPECT_TRUE(has(ds, 6, "output 'own': optional: is for an entry of one of this file's includes"));
  EXPECT_TRUE(has(ds, 7, "output 'odd': optional: is true or false"));
}

// An included file's outputs: are checked like a top file's, and a file
// included twice reports each broken entry once, at its own file and line.
TEST_F(Loader, ABrokenInterfaceEntryIsReportedOnceInTheIncludedFile) {
  dir.write("piece.yaml", R"(nodes:
  r: {type: seq.range, params: {count: 3}}
outputs:
  values: r.values
  typo: {form: r.values}
  empty: {file: x}
)");
  auto ds = errors(R"(include:
  one: piece.yaml
  two: piece.yaml
nodes:
  a: {type: seq.slice, in: {frames: one.values}}
)");
  auto at = [&](int line, const std::string& fragment) {
    int n = 0;
    for (const auto& d : ds)
      if (d.loc.file.find("piece.yaml") != std::string::npos && d.loc.line == line &&
          d.message.find(fragment) != std::string::npos)
        ++n;
    return n;
  };
  EXPECT_EQ(at(5, "output 'typo': unknown key 'form' (did you mean 'from'?)"), 1);
  EXPECT_EQ(at(5, "output 'typo': needs from: node.port"), 1);
  EXPECT_EQ(at(6, "output 'empty': needs from: node.port"), 1);
  EXPECT_EQ(ds.size(), 3u);

  dir.write("piece.yaml", "nodes:\n  r: {type: seq.range}\noutputs: [r.values]\n");
  ds = errors("include:\n  one: piece.yaml\n");
  EXPECT_EQ(at(3, "outputs: must map a name to node.port"), 1);
}

// defaults: give every node of a type in the file its params where the node
// does not set them; the files it includes keep their own.
TEST_F(Loader, TypeDefaultsApplyToTheFilesOwnNodesAndYieldToTheirParams) {
  dir.write("inner.yaml", R"(defaults:
  seq.range: {count: 3, step: 2}
nodes:
  plain: {type: seq.range}
  own: {type: seq.range, params: {count: 9}}
)");
  auto f = dir.write("top.yaml", R"(defaults:
  seq.range: {count: 5}
include:
  in: inner.yaml
nodes:
  here: {type: seq.range}
  set: {type: seq.range, params: {count: 1}}
)");
  const GraphDef g = load_graph(f.string());  // kept: v refers into it
  const Variant& v = g.variants[0];
  EXPECT_EQ(v.nodes.at("here").params.get_int("count"), 5);
  EXPECT_EQ(v.nodes.at("here").params.get_float("step"), 1.0);      // the type's own default
  EXPECT_EQ(v.nodes.at("set").params.get_int("count"), 1);          // the node's own param wins
  EXPECT_EQ(v.nodes.at("in/plain").params.get_int("count"), 3);     // the included file's defaults, not the top's
  EXPECT_EQ(v.nodes.at("in/plain").params.get_float("step"), 2.0);
  EXPECT_EQ(v.nodes.at("in/own").params.get_int("count"), 9);
  LoadOptions o;
  o.sets = {"here.count=8"};
  EXPECT_EQ(load_graph(f.string(), o).variants[0].nodes.at("here").params.get_int("count"), 8);  // --set wins

  auto ds = errors("defaults:\n  seq.rnage: {count: 2}\n  seq.slice: {stpo: 2}\n  seq.range: {count: -1}\nnodes:\n  r: {type: seq.range}\n");
  EXPECT_TRUE(has(ds, 2, "defaults: unknown node type 'seq.rnage' (did you mean 'seq.range'?)"));
  EXPECT_TRUE(has(ds, 3, "defaults: seq.slice has no param 'stpo' (did you mean 'stop'?)"));
  EXPECT_TRUE(has(ds, 4, "param 'count'"));  // typed where a node takes it, at the default's line
}

// A var reaches every file below that declares it, through files that do not.
TEST_F(Loader, VarsPassThroughFilesThatDoNotDeclareThem) {
  dir.write("inner.yaml", "vars: {n: 2}\nnodes:\n  r: {type: seq.range, params: {count: \"${n}\"}}\n");
  dir.write("middle.yaml", "include:\n  i: inner.yaml\n");
  auto f = dir.write("top.yaml", "vars: {n: 7}\ninclude:\n  m: middle.yaml\n");
  EXPECT_EQ(load_graph(f.string()).variants[0].nodes.at("m/i/r").params.get_int("count"), 7);
  auto alone = dir.write("alone.yaml", "include:\n  m: middle.yaml\n");
  EXPECT_EQ(load_graph(alone.string()).variants[0].nodes.at("m/i/r").params.get_int("count"), 2);
}

TEST_F(Loader, SweepGridAndZipMakeVariants) {
  auto f = dir.write("g.yaml", R"(vars: {n: 4, seed: 1}
nodes:
  r: {type: seq.range, params: {count: "${n}"}}
  s: {type: seq.slice, in: {frames: r.values}}
sweep:
  grid: {s.stop: [1, 2, 3]}
  zip: {n: [4, 5], seed: [1, 2]}
)");
  GraphDef g = load_graph(f.string());
  ASSERT_EQ(g.variants.size(), 6u);
  EXPECT_EQ(g.variants[0].label, "s.stop=1,n=4,seed=1");
  Plan p = make_plan(g);
  // r depends only on n: two distinct r nodes; s differs in all six variants.
  int r = 0, s = 0;
  for (auto& n : p.nodes) (n.graph_id == "r" ? r : s)++;
  EXPECT_EQ(r, 2);
  EXPECT_EQ(s, 6);
}

TEST_F(Loader, SetOverridesVarsAndParamsAndReportsUnknownNames) {
  auto f = dir.write("g.yaml", "vars: {n: 4}\nnodes:\n  r: {type: seq.range, params: {count: \"${n}\"}}\n");
  LoadOptions o;
  o.sets = {"n=9", "r.step=0.25"};
  GraphDef g = load_graph(f.string(), o);
  EXPECT_EQ(g.variants[0].nodes.at("r").params.get_int("count"), 9);
  EXPECT_EQ(g.variants[0].nodes.at("r").params.get_float("step"), 0.25);
  auto ds = errors("vars: {n: 4}\nnodes:\n  r: {type: seq.range}\n", {"m=1", "q.step=2", "r.count=abc"});
  EXPECT_EQ(ds.size(), 3u);
}

// A node's params bound to an options struct: the defaults are the struct's,
// ranges and choices are the spec's, the declaration order is kept, and
// read() gives the struct back with what the graph set.
TEST(ParamBinding, DeclaresTheStructsDefaultsAndReadsTheParamsBack) {
  struct Inner {
    int levels = 2;
    std::string rule = "max";
  };
  struct Options {
    double epsilon = 0.002;
    bool flag = true;
    uint64_t seed = 7;
    std::vector<double> markers{1, 2};
    Inner inner;
    int untouched = 42;  // not bound: read() keeps the base's
  };
  const auto binding = ParamBinding<Options>()
                           .add("epsilon", &Options::epsilon, "threshold", 0, 1)
                           .add("levels", &Options::inner, &Inner::levels, "levels", 0, 8)
                           .choice("rule", &Options::inner, &Inner::rule, {"max", "all"}, "rule")
                           .add("flag", &Options::flag, "flag")
                           .add("seed", &Options::seed, "seed", 0, 1e15)
                           .add("markers", &Options::markers, "markers");
  const NodeSpec spec = binding.declare(NodeSpec("test.bound", "1", "bound params"));
  std::vector<std::string> names;
  for (auto& p : spec.params()) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"epsilon", "levels", "rule", "flag", "seed", "markers"}));
  EXPECT_EQ(std::get<double>(*spec.find_param("epsilon")->default_value), 0.002);
  EXPECT_EQ(std::get<int64_t>(*spec.find_param("levels")->default_value), 2);
  EXPECT_EQ(spec.find_param("levels")->max, 8.0);
  EXPECT_EQ(spec.find_param("rule")->kind, ParamKind::Choice);
  EXPECT_NE(spec.find_param("rule")->check(ParamValue(std::string("maxx"))), "");
  EXPECT_EQ(spec.find_param("flag")->kind, ParamKind::Bool);
  EXPECT_EQ(std::get<int64_t>(*spec.find_param("seed")->default_value), 7);
  EXPECT_EQ(std::get<std::vector<double>>(*spec.find_param("markers")->default_value), (std::vector<double>{1, 2}));

  Params p;
  p.set("epsilon", 0.5), p.set("levels", int64_t(3)), p.set("rule", std::string("all")), p.set("flag", false);
  p.set("seed", int64_t(9)), p.set("markers", std::vector<double>{4});
  Options base;
  base.untouched = 5;
  const Options o = binding.read(p, base);
  EXPECT_EQ(o.epsilon, 0.5);
  EXPECT_EQ(o.inner.levels, 3);
  EXPECT_EQ(o.inner.rule, "all");
  EXPECT_FALSE(o.flag);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_EQ(o.markers, (std::vector<double>{4}));
  EXPECT_EQ(o.untouched, 5);
}

// The run page's drawings by include (graph/run/dot_views.h): every plan node is
// drawn as itself in exactly one drawing; the overview has each include as
// one box linked to its drawing and none of the include's own nodes; the
// include's drawing has them, and a dashed stand-in for what feeds it from
// outside; three or more picture nodes are one box with a drawing of their own.
TEST_F(Loader, TheGraphDrawnByIncludeShowsEveryNodeOnceAndEachIncludeAsOneBox) {
  dir.write("lib/sub.yaml",
            "vars: {size: 8}\nnodes:\n  n: {type: map.noise, params: {size: \"${size}\"}}\n  b: {type: map.blur, in: {map: n.map}}\n"
            "  c: {type: map.blur, in: {map: b.map}}\noutputs:\n  map: c.map\n");
  const GraphDef g = load_graph(dir.write("top.yaml",
                                          "include:\n  sub: lib/sub.yaml\nnodes:\n"
                                          "  top_blur: {type: map.blur, in: {map: sub.map}}\n"
                                          "  model: {type: face.procedural}\n"
                                          "  face: {type: face.instance, in: {model: model.model}}\n"
                                          "  r1: {type: render.mesh, in: {mesh: face.mesh}}\n"
                                          "  r2: {type: render.mesh, in: {mesh: face.mesh}, params: {width: 300}}\n"
                                          "  r3: {type: render.mesh, in: {mesh: face.mesh}, params: {width: 200}}\n")
                                    .string());
  const Plan plan = make_plan(g);
  const std::vector<DotStyle> styles(plan.nodes.size(), DotStyle{"#b7e4a7", "tip", ""});
  const auto views = include_views(plan, styles);
  ASSERT_EQ(views.size(), 3u);  // the overview, sub/, the overview's pictures
  ASSERT_TRUE(views.count("") && views.count("sub/") && views.count("~pictures"));
  for (const auto& n : plan.nodes) {  // as itself: not a dashed stand-in of what feeds a drawing from outside
    int drawn = 0;
    for (const auto& [prefix, dot] : views) {
      std::istringstream lines(dot);
      for (std::string line; std::getline(lines, line);)
        drawn += line.rfind("  \"" + n.id + "\" [label=", 0) == 0 && line.find("dashed") == std::string::npos;
    }
    EXPECT_EQ(drawn, 1) << n.id;
  }
  const std::string& top = views.at("");
  EXPECT_NE(top.find("\"sub/\" [label=\"sub/\\n3 nodes\", shape=box3d"), std::string::npos) << top;
  EXPECT_NE(top.find("URL=\"#graph-sub/\""), std::string::npos) << top;
  EXPECT_NE(top.find("\"sub/\" -> \"top_blur\""), std::string::npos) << top;
  EXPECT_NE(top.find("3 pictures"), std::string::npos) << top;
  EXPECT_EQ(top.find("\"sub/n\""), std::string::npos) << top;
  const std::string& sub = views.at("sub/");
  EXPECT_NE(sub.find("\"sub/n\" -> \"sub/b\" [label=\"map -> map\"]"), std::string::npos) << sub;
  const std::string& pictures = views.at("~pictures");
  EXPECT_NE(pictures.find("\"face\" [label=\"face\", style=\"rounded,dashed\""), std::string::npos) << pictures;  // what feeds them
}

// A drawing of many boxes names an edge's ports in its tooltip (a label per
// edge widens every rank) and packs its ranks; a small one labels them.
TEST_F(Loader, ADrawingOfManyBoxesMovesThePortNamesIntoTooltips) {
  std::string chain = "nodes:\n  n0: {type: map.noise, params: {size: 8}}\n";
  for (int i = 1; i <= 24; ++i) chain += fmt::format("  n{}: {{type: map.blur, in: {{map: n{}.map}}}}\n", i, i - 1);
  const GraphDef g = load_graph(dir.write("chain.yaml", chain).string());
  const Plan plan = make_plan(g);
  const auto views = include_views(plan, std::vector<DotStyle>(plan.nodes.size(), DotStyle{"#b7e4a7", "tip", ""}));
  const std::string& dot = views.at("");
  EXPECT_NE(dot.find("\"n0\" -> \"n1\" [tooltip=\"map -> map\"]"), std::string::npos) << dot;
  EXPECT_EQ(dot.find("[label=\"map -> map\"]"), std::string::npos) << dot;
  EXPECT_NE(dot.find("ranksep=0.3;"), std::string::npos) << dot;
}

// An include's defaults: reach every node of the included file and of what
// it includes in turn, over that file's own defaults:, under a node's own
// params; a bad one is an error at the line of the include that wrote it.
TEST_F(Loader, AnIncludesDefaultsReachItsNodesAndTheirIncludesButNotTheirOwnParams) {
  dir.write("lib/leaf.yaml", "nodes:\n  deep: {type: map.noise}\noutputs:\n  map: deep.map\n");
  dir.write("lib/mid.yaml", R"(defaults:
  map.noise: {octaves: 3, seed: 9}
include:
  leaf: leaf.yaml
nodes:
  plain: {type: map.noise}
  own: {type: map.noise, params: {octaves: 5}}
outputs:
  map: plain.map
)");
  const GraphDef g = load_graph(dir.write("top.yaml", R"(include:
  mid: {file: lib/mid.yaml, defaults: {map.noise: {octaves: 2, size: 16}}}
nodes:
  here: {type: map.noise}
)").string());
  const auto& n = g.variants[0].nodes;
  EXPECT_EQ(n.at("mid/plain").params.get_int("octaves"), 2);  // the include's, over the file's own 3
  EXPECT_EQ(n.at("mid/plain").params.get_int("seed"), 9);     // the file's own, where the include says nothing
  EXPECT_EQ(n.at("mid/own").params.get_int("octaves"), 5);    // a node's own param stays
  EXPECT_EQ(n.at("mid/leaf/deep").params.get_int("octaves"), 2);  // and it reaches the include's includes
  EXPECT_EQ(n.at("mid/leaf/deep").params.get_int("size"), 16);
  EXPECT_EQ(n.at("mid/leaf/deep").params.get_int("seed"), 1);  // mid's own defaults: stay mid's
  EXPECT_EQ(n.at("here").params.get_int("octaves"), 4);        // the including file's nodes: untouched
  const auto e = errors("include:\n  mid: {file: lib/mid.yaml, defaults: {map.noise: {octaves: 99}}}\n");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].loc.line, 2);
  EXPECT_NE(e[0].message.find("defaults: map.noise: param 'octaves' 99 is above the maximum 16"), std::string::npos) << e[0].message;
}

// An output's picture: is the render.mesh-per-frame and image.row nodes a
// graph would write by hand, with their cache keys: options go to the step
// that takes them, a sequence given as an option runs per frame with the
// meshes, the file's defaults: and --set reach the made nodes, and what no
// step takes is an error at its line.
TEST_F(Loader, APictureOutputIsTheNodesWrittenByHandWithTheirKeys) {
  const std::string common = R"(defaults:
  render.mesh: {width: 96, height: 120}
nodes:
  model: {type: face.procedural, params: {rows: 24}}
  set: {type: face.expression_set, in: {model: model.model}, params: {expressions: [browDown_L=1, mouthSmile_L=1]}}
  faces: {type: face.instance, foreach: expression, in: {model: model.model, expression: set.expressions}}
  rest: {type: face.instance, in: {model: model.model}}
  maps: {type: tensor.from_mesh, foreach: mesh, in: {mesh: faces.mesh}, params: {size: 16}}
)";
  const GraphDef by_hand = load_graph(
      dir.write("hand.yaml",
                common + R"(  drawn: {type: render.mesh, foreach: [mesh, map], in: {mesh: faces.mesh, map: maps.map, frame_on: rest.mesh},
          params: {property: displacement, range: 0.03}}
  row: {type: image.row, in: {images: drawn.image}, params: {columns: 1}}
  rest_drawn: {type: render.mesh, in: {mesh: rest.mesh}}
outputs:
  faces: row.image
  rest: rest_drawn.image
)")
          .string());
  const GraphDef asked =
      load_graph(dir.write("asked.yaml", common + R"(  first: {type: seq.slice, in: {frames: faces.mesh}, params: {stop: 1}}
outputs:
  faces: {from: faces.mesh, picture: {map: maps.map, frame_on: rest.mesh, property: displacement, range: 0.03, columns: 1}}
  rest: {from: rest.mesh, picture: true}
  first: {from: first.frames, picture: true}   # seq<any> out of seq.slice: meshes, as its input is given
)")
                     .string());
  const Plan hand_plan = make_plan(by_hand), asked_plan = make_plan(asked);
  auto key_of = [](const Plan& p, const std::string& id) {
    for (const auto& n : p.nodes)
      if (n.id == id) return n.key.hex();
    ADD_FAILURE() << "no node " << id;
    return std::string();
  };
  EXPECT_EQ(key_of(asked_plan, "faces_mesh"), key_of(hand_plan, "drawn"));
  EXPECT_EQ(key_of(asked_plan, "faces_row"), key_of(hand_plan, "row"));
  EXPECT_EQ(key_of(asked_plan, "rest_mesh"), key_of(hand_plan, "rest_drawn"));
  const Variant& v = asked.variants[0];
  EXPECT_EQ(v.nodes.at("faces_mesh").foreach_ports, (std::vector<std::string>{"mesh", "map"}));
  EXPECT_EQ(v.nodes.at("faces_mesh").params.get_int("width"), 96);  // the file's defaults:
  EXPECT_TRUE(v.nodes.at("rest_mesh").foreach_ports.empty());
  EXPECT_FALSE(v.nodes.count("rest_row"));  // one mesh: one picture, no row
  ASSERT_EQ(v.outputs.size(), 3u);
  EXPECT_EQ(v.outputs[0].from.str(), "faces_row.image");
  EXPECT_EQ(v.outputs[1].from.str(), "rest_mesh.image");
  EXPECT_EQ(v.nodes.at("first_mesh").type_name, "render.mesh");
  EXPECT_EQ(v.outputs[2].from.str(), "first_row.image");
  LoadOptions o;
  o.sets = {"faces_mesh.range=0.05"};
  EXPECT_FLOAT_EQ(float(load_graph((dir.path / "asked.yaml").string(), o).variants[0].nodes.at("faces_mesh").params.get_float("range")),
                  0.05f);

  auto ds = errors(common +
                   "  faces_row: {type: seq.range}\noutputs:\n  faces: {from: faces.mesh, picture: {colums: 2}}\n"
                   "  set: {from: set.expressions, picture: true}\n  odd: {from: rest.mesh, picture: maybe}\n");
  EXPECT_TRUE(has(ds, 11, "output 'faces': picture: render.mesh and image.row takes no 'colums' (did you mean 'columns'?)"));
  EXPECT_TRUE(has(ds, 11, "output 'faces': picture: makes node 'faces_row', which the file has already"));
  EXPECT_TRUE(has(ds, 12, "output 'set': picture: no node type draws a "));
  EXPECT_TRUE(has(ds, 13, "output 'odd': picture: is true, false or a mapping of options"));
}
