#pragma once
// The node API. A node type declares its typed inputs, outputs and params and
// a version (NodeSpec), says what its result depends on beyond those
// (Node::hash, Gaffer-style, separate from computing it), and computes
// (Node::compute) from a ComputeContext.
//
// Worked example (a complete node; registering it is the last line). Each
// port is declared once, as a typed handle (ports.h), and read and written
// with it; params that are a stage's options struct bind to its members
// (param_binding.h):
//
//   class ScaleNode final : public furrow::Node {
//     static constexpr furrow::In<furrow::FloatMap> kMap{"map"};
//     static constexpr furrow::Out<furrow::FloatMap> kScaled{"map"};
//    public:
//     static furrow::NodeSpec describe() {
//       return furrow::NodeSpec("map.scale", "1", "Multiplies every texel by a factor.")
//           .input(kMap, "map to scale")
//           .output(kScaled, "scaled map")
//           .param_float("factor", 1.0, "multiplier", -1e6, 1e6);
//     }
//     void compute(furrow::ComputeContext& ctx) const override {
//       auto out = std::make_shared<furrow::FloatMap>(*ctx.in(kMap));
//       for (float& x : out->data) x *= float(ctx.params().get_float("factor"));
//       ctx.out(kScaled, std::move(out));
//     }
//   };
//   FURROW_NODE(ScaleNode);
//
// A foreach node whose frames share costly state (a factorization, a
// correspondence) builds it once per run in setup(), and every frame reads it:
//
//     struct Factored : furrow::FrameSetup { Solver solver; };
//     std::unique_ptr<const furrow::FrameSetup> setup(furrow::ComputeContext& ctx) const override {
//       auto s = std::make_unique<Factored>();
//       s->solver.factorize(*ctx.in(kRest));    // a port not iterated over
//       return s;
//     }
//     void compute(furrow::ComputeContext& ctx) const override {  // once per frame
//       const auto& solver = ctx.setup<Factored>().solver;
//       ctx.out(kMeshOut, solve(solver, *ctx.in(kFrame)));
//     }
//
// A sequence output too long to hold (a frame per test map, per capture
// frame) is appended a frame at a time; each frame goes to the cache at once:
//
//     void compute(furrow::ComputeContext& ctx) const override {   // kMaps: Out<Seq<FloatMap>>
//       for (int i = 0; i < 10000; ++i) ctx.append_frame(kMaps, make_map(i));
//     }
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "graph/api/hash.h"
#include "graph/api/params.h"
#include "graph/api/ports.h"
#include "graph/api/value.h"

namespace furrow {

struct PortSpec {
  std::string name;
  std::string type;  // a registered value type name, "seq<T>", or "any"
  std::string doc;
  bool optional = false;
  // Not empty: the node keeps every frame of this sequence input in memory
  // at once (sequences otherwise stream, a frame at a time), and why. The
  // engine warns when such a sequence would not fit in --mem-limit.
  std::string holds_whole;
};

class NodeSpec {
 public:
  NodeSpec() = default;
  NodeSpec(std::string type, std::string version, std::string doc)
      : type_(std::move(type)), version_(std::move(version)), doc_(std::move(doc)) {}

  NodeSpec& input(std::string name, std::string type, std::string doc, bool optional = false);
  // Inputs the graph names (any number, each of `type`, all optional), for a
  // node that combines what it is given under the names it is given them
  // (metrics.merge); ComputeContext::input_ports() lists the connected ones.
  NodeSpec& named_inputs(std::string type, std::string doc);
  // Declares that the node holds all of sequence input `name` in memory
  // (see PortSpec::holds_whole). Throws std::logic_error for an undeclared
  // or non-sequence input.
  NodeSpec& holds_whole_sequence(const std::string& name, std::string why);
  NodeSpec& output(std::string name, std::string type, std::string doc);
  // The same with typed port handles (ports.h): the type, and whether an
  // input is optional, come from the handle.
  template <class T>
  NodeSpec& input(In<T> port, std::string doc) { return input(port.name, PortValue<T>::name(), std::move(doc), false); }
  template <class T>
  NodeSpec& input(OptionalIn<T> port, std::string doc) { return input(port.name, PortValue<T>::name(), std::move(doc), true); }
  template <class T>
  NodeSpec& holds_whole_sequence(In<Seq<T>> port, std::string why) { return holds_whole_sequence(port.name, std::move(why)); }
  template <class T>
  NodeSpec& output(Out<T> port, std::string doc) { return output(port.name, PortValue<T>::name(), std::move(doc)); }
  NodeSpec& param(ParamSpec p);
  NodeSpec& param_bool(std::string name, bool def, std::string doc);
  NodeSpec& param_int(std::string name, int64_t def, std::string doc, std::optional<double> min = {}, std::optional<double> max = {});
  NodeSpec& param_float(std::string name, double def, std::string doc, std::optional<double> min = {}, std::optional<double> max = {});
  NodeSpec& param_string(std::string name, std::string def, std::string doc);
  NodeSpec& param_choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
  // A path param; `input_file` puts the file's content into the cache key.
  NodeSpec& param_path(std::string name, std::optional<std::string> def, std::string doc, bool input_file = true);
  NodeSpec& param_floats(std::string name, std::vector<double> def, std::string doc);
  NodeSpec& param_strings(std::string name, std::vector<std::string> def, std::string doc);
  // A list whose every entry is one of `choices` (furrow validate names a stray one).
  NodeSpec& param_choices(std::string name, std::vector<std::string> def, std::vector<std::string> choices, std::string doc);
  // An int param (default 1) that is the number of processes the node
  // computes in (data-parallel ranks): a cluster executor asks for that many
  // tasks for the node's job. At 1 it stays out of the cache key.
  NodeSpec& ranks_param(std::string name, std::string doc, int64_t max);

  const std::string& type() const { return type_; }
  const std::string& version() const { return version_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::optional<PortSpec>& named_inputs() const { return named_inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  const PortSpec* find_input(const std::string& n) const;
  const PortSpec* find_output(const std::string& n) const;
  const ParamSpec* find_param(const std::string& n) const;
  // The ranks param's name; empty for a node that computes in one process.
  const std::string& ranks_param() const { return ranks_param_; }
  // The processes a node of this type with `params` computes in: its ranks
  // param's value, 1 without one.
  int ranks(const Params& params) const { return ranks_param_.empty() ? 1 : int(params.get_int(ranks_param_)); }

 private:
  std::string type_, version_, doc_;
  std::vector<PortSpec> inputs_, outputs_;
  std::optional<PortSpec> named_inputs_;
  std::vector<ParamSpec> params_;
  std::string ranks_param_;
};

// Thrown by ComputeContext::check_cancelled; the scheduler reports the node
// as skipped (cancelled), not failed.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

// Progress of one node: `done` of `total` units (epochs, frames, iterations)
// and a short status message such as "loss 0.031".
class Progress {
 public:
  virtual ~Progress() = default;
  virtual void update(double done, double total, const std::string& message = {}) = 0;
};

class Logger {
 public:
  virtual ~Logger() = default;
  virtual void info(const std::string& msg) = 0;
  virtual void warn(const std::string& msg) = 0;
};

// State a foreach node shares across the frames of one run (see Node::setup).
struct FrameSetup {
  virtual ~FrameSetup() = default;
};

// Where one compute call stands among the processes a node computes in (a
// node with a ranks param, NodeSpec::ranks_param): rank 0 is the engine's
// own call and alone sets outputs; ranks 1 .. ranks - 1 are `furrow rank`
// processes the engine starts (or a Slurm job's tasks), given the same
// params and inputs. They meet through `rendezvous`, a file in the node's
// work folder that none of them has used before.
struct RankInfo {
  int rank = 0, ranks = 1;
  std::filesystem::path rendezvous;
  bool across_machines = false;  // Slurm placed them: meet at the host's address, not loopback
};

class ComputeContext {
 public:
  virtual ~ComputeContext() = default;

  virtual ValuePtr input(const std::string& port) const = 0;  // null if optional and unconnected
  bool has_input(const std::string& port) const { return input(port) != nullptr; }
  // The connected input ports, by name.
  virtual std::vector<std::string> input_ports() const = 0;
  template <class T>
  std::shared_ptr<const T> in(const std::string& port) const;

  // Through a port's handle (ports.h): a required input is never null, an
  // optional one is null when unconnected.
  template <class T>
  std::shared_ptr<const typename PortValue<T>::type> in(In<T> port) const;
  template <class T>
  std::shared_ptr<const typename PortValue<T>::type> in(OptionalIn<T> port) const {
    return in<typename PortValue<T>::type>(port.name);
  }
  template <class T>
  bool has(OptionalIn<T> port) const { return has_input(port.name); }

  virtual void set_output(const std::string& port, ValuePtr v) = 0;
  // A value of a static type is checked when it compiles; a type-erased one
  // (a ValuePtr passed along) when it is written.
  template <class T, class V>
  void out(Out<T> port, std::shared_ptr<V> v) {
    set_output(port.name, checked<typename PortValue<T>::type>(port.name, std::shared_ptr<const V>(std::move(v))));
  }
  template <class T, class V>
  void append_frame(Out<Seq<T>> port, std::shared_ptr<V> frame, std::optional<double> time = std::nullopt) {
    append_frame(port.name, checked<typename PortValue<T>::type>(port.name, std::shared_ptr<const V>(std::move(frame))), time);
  }
  template <class T>
  void out(const std::string& port, std::shared_ptr<T> v) { set_output(port, std::shared_ptr<const T>(std::move(v))); }
  // Adds `frame` to the seq<T> output `port`, built a frame at a time: the
  // frame goes to the cache now and the output refers to it, so an output
  // larger than memory is never held (a port is appended to or set, not
  // both; a node that appends nothing to a port has set none). For nodes
  // that run once; a foreach node's per-frame outputs are sequences already.
  // With `time` (seconds), every frame of the port has one; the output
  // carries them as its frame times.
  virtual void append_frame(const std::string& port, ValuePtr frame, std::optional<double> time) = 0;
  void append_frame(const std::string& port, ValuePtr frame) { append_frame(port, std::move(frame), std::nullopt); }

  virtual const Params& params() const = 0;
  virtual Progress& progress() = 0;
  virtual Logger& log() = 0;
  virtual bool cancelled() const = 0;
  void check_cancelled() const {
    if (cancelled()) throw Cancelled();
  }
  // Deterministic seed derived from the node's cache key (and frame).
  virtual uint64_t seed() const = 0;
  // The frame index when the node runs per frame (`foreach`).
  virtual std::optional<size_t> frame() const = 0;
  // A folder that survives crashes, for checkpoints and files a value
  // names; keyed by the node's key, so every process computing that key
  // shares it (on a cache whose locks do not reach across machines, two may
  // at once). Write a file whole (write_file_atomic), a folder in an
  // AttemptFolder then publish_folder (base/io/attempt_folder.h).
  virtual std::filesystem::path work_dir() const = 0;
  // The thread budget of this run (--jobs); nodes that parallelise internally honour it.
  virtual int jobs() const = 0;
  // The node's id in the graph and its type, for messages.
  virtual std::string node_id() const = 0;
  // The node's id in the plan alone (include prefixes, no frame): what
  // `--set ID.param=value` names.
  virtual std::string plan_id() const { return node_id(); }
  // Advice a message can give that works on whatever graph the user ran:
  // "--set ID.param=value" for one of this node's params.
  std::string set_advice(const std::string& param, const std::string& value) const {
    return "--set " + plan_id() + "." + param + "=" + value;
  }
  // In a foreach node's per-frame compute: what its setup() built for this
  // run (null when it built nothing, and outside per-frame calls).
  virtual const FrameSetup* frame_setup() const { return nullptr; }
  // This call's rank (RankInfo); rank 0 of 1 for a node without ranks.
  virtual RankInfo rank_info() const { return {}; }
  // The same, as the node's own type; throws when there is none.
  template <class T>
  const T& setup() const;

 private:
  template <class Want, class V>
  ValuePtr checked(const char* port, std::shared_ptr<const V> v) const {
    if constexpr (std::is_same_v<V, Value>) {
      if (v && !dynamic_cast<const Want*>(v.get()))
        throw std::logic_error(node_id() + ": output '" + port + "' given a " + v->type_name());
    } else {
      static_assert(std::is_base_of_v<Want, V>, "a value of another type than the output's");
    }
    return v;
  }
};

// What `furrow validate` can know of a value before anything runs, for the
// checks that would otherwise fail hundreds of entries into a run (see
// Node::infer). For a sequence, map_size is each frame's.
struct StaticFacts {
  std::optional<size_t> frames;  // a sequence's length
  std::optional<int> map_size;   // a float_map's height and width
};
using FactsByPort = std::map<std::string, StaticFacts>;
// The same through a port's handle: what is known of an input (null:
// nothing, or unconnected), and an output's facts to fill in.
template <class T>
const StaticFacts* facts_of(const FactsByPort& in, In<T> port) {
  auto it = in.find(port.name);
  return it == in.end() ? nullptr : &it->second;
}
template <class T>
const StaticFacts* facts_of(const FactsByPort& in, OptionalIn<T> port) {
  auto it = in.find(port.name);
  return it == in.end() ? nullptr : &it->second;
}
template <class T>
StaticFacts& facts_of(FactsByPort& out, Out<T> port) {
  return out[port.name];
}

class Node {
 public:
  virtual ~Node() = default;
  // At validate, in graph order: what this node's outputs will be (`out`,
  // by output port) from its params and what is known of its inputs (`in`,
  // by connected port; a foreach port's facts are one frame's, and the
  // engine gives a foreach node's outputs their frame count itself). Throw
  // std::invalid_argument for what cannot run (a map size the node cannot
  // take): furrow validate reports it at the node's line before anything
  // computes. Default: nothing known, nothing checked.
  //   void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
  //     facts_of(out, kMap).map_size = map_params().read(p).size;
  //   }
  virtual void infer(const Params& params, const FactsByPort& in, FactsByPort& out) const {}
  // What the result depends on beyond type, version, params and input keys
  // (e.g. a model file named by a string param). Default: nothing more.
  virtual void hash(const Params& params, Hasher& h) const {}
  // For a foreach node: state all of one run's frames share, built once from
  // the params and the inputs that are not iterated over (those ports read
  // as unset here), after the cache is checked (never when every frame is
  // cached) and before the first frame computes. Frames then run in
  // parallel and read it through ComputeContext::setup<T>(), so it must not
  // change during compute. The node's cache key covers everything it reads.
  // Default: no setup.
  virtual std::unique_ptr<const FrameSetup> setup(ComputeContext& ctx) const { return nullptr; }
  virtual void compute(ComputeContext& ctx) const = 0;
};

struct NodeType {
  NodeSpec spec;
  std::function<std::unique_ptr<Node>()> make;
  std::string origin;  // "builtin" or the plugin file
};

// --- implementation of the typed accessor ---
std::string describe_type_mismatch(const std::string& node, const std::string& port, const std::string& want,
                                   const std::string& got);

template <class T>
std::shared_ptr<const T> ComputeContext::in(const std::string& port) const {
  ValuePtr v = input(port);
  if (!v) return nullptr;
  auto t = std::dynamic_pointer_cast<const T>(v);
  if (!t) throw std::runtime_error(describe_type_mismatch(node_id(), port, typeid(T).name(), v->type_name()));
  return t;
}

template <class T>
std::shared_ptr<const typename PortValue<T>::type> ComputeContext::in(In<T> port) const {
  auto v = in<typename PortValue<T>::type>(port.name);
  if (!v) throw std::logic_error(node_id() + ": required input '" + port.name + "' has no value");
  return v;
}

template <class T>
const T& ComputeContext::setup() const {
  const auto* t = dynamic_cast<const T*>(frame_setup());
  if (!t) throw std::logic_error(node_id() + ": the node's per-run setup is missing (setup() is for foreach nodes)");
  return *t;
}

}  // namespace furrow
