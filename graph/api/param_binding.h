#pragma once
// Node params bound to the members of a stage's options struct, so that each
// knob is written once: its name, doc, range or choices here, its default the
// struct's own (a default-constructed T), and reading it back is one call.
//
//   const ParamBinding<AdaptiveLoopOptions>& subdivision_params() {
//     static const auto b = ParamBinding<AdaptiveLoopOptions>()
//         .add("epsilon", &AdaptiveLoopOptions::epsilon, "threshold on |property|", 0, 1e9)
//         .choice("rule", &AdaptiveLoopOptions::rule, {"max", "all"}, "which vertices decide")
//         .add("levels", &AdaptiveLoopOptions::levels, "refinement levels", 0, 8);
//     return b;
//   }
//   describe():  return subdivision_params().declare(NodeSpec("mesh.subdivide", "3", "..."));
//   compute():   const AdaptiveLoopOptions o = subdivision_params().read(ctx.params());
//
// The order of add() calls is the order of the node's params: the cache key
// hashes them in that order, so keep it when moving a node onto a binding.
// Member types: double and float (float param), int, int64_t, uint64_t
// (int param), bool, std::string (string; choice with choice(); a path with
// path() or required_path()), std::vector<double>, std::vector<std::string>
// (choices() for a list of choices).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "graph/api/node.h"

namespace furrow {

template <class T>
class ParamBinding {
 public:
  template <class M>
  ParamBinding& add(std::string name, M T::*member, std::string doc, std::optional<double> min = {}, std::optional<double> max = {}) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { declare_one(s, name, d.*member, doc, min, max); });
    readers_.push_back([=](const Params& p, T& o) { read_one(p, name, o.*member); });
    return *this;
  }
  // A member of a member (VaeTrainOptions::arch, VaeArchitecture::latent), so
  // one binding keeps a node's params in the order its spec has always had
  // (the order is part of the cache key).
  template <class S, class M>
  ParamBinding& add(std::string name, S T::*outer, M S::*member, std::string doc, std::optional<double> min = {},
                    std::optional<double> max = {}) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { declare_one(s, name, (d.*outer).*member, doc, min, max); });
    readers_.push_back([=](const Params& p, T& o) { read_one(p, name, (o.*outer).*member); });
    return *this;
  }
  // A string member that must be one of `choices` (furrow validate names a stray one).
  ParamBinding& choice(std::string name, std::string T::*member, std::vector<std::string> choices, std::string doc) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { s.param_choice(name, d.*member, choices, doc); });
    readers_.push_back([=](const Params& p, T& o) { o.*member = p.get_string(name); });
    return *this;
  }
  template <class S>
  ParamBinding& choice(std::string name, S T::*outer, std::string S::*member, std::vector<std::string> choices, std::string doc) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { s.param_choice(name, (d.*outer).*member, choices, doc); });
    readers_.push_back([=](const Params& p, T& o) { (o.*outer).*member = p.get_string(name); });
    return *this;
  }

  // A list whose every entry is one of `choices`.
  ParamBinding& choices(std::string name, std::vector<std::string> T::*member, std::vector<std::string> choices, std::string doc) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { s.param_choices(name, d.*member, choices, doc); });
    readers_.push_back([=](const Params& p, T& o) { o.*member = p.get_strings(name); });
    return *this;
  }
  // A path (relative paths anchored at the graph file); `input_file` puts
  // the file's content into the cache key. path() defaults to the member's
  // value; required_path() has no default: the graph must give it.
  ParamBinding& path(std::string name, std::string T::*member, std::string doc, bool input_file = true) {
    declarations_.push_back([=](NodeSpec& s, const T& d) { s.param_path(name, d.*member, doc, input_file); });
    readers_.push_back([=](const Params& p, T& o) { o.*member = p.get_string(name); });
    return *this;
  }
  ParamBinding& required_path(std::string name, std::string T::*member, std::string doc, bool input_file = true) {
    declarations_.push_back([=](NodeSpec& s, const T&) { s.param_path(name, std::nullopt, doc, input_file); });
    readers_.push_back([=](const Params& p, T& o) { o.*member = p.get_string(name); });
    return *this;
  }

  // Declares every bound param on `spec`, defaults from T{}.
  NodeSpec& declare(NodeSpec& spec) const {
    const T defaults{};
    for (const auto& d : declarations_) d(spec, defaults);
    return spec;
  }
  NodeSpec declare(NodeSpec&& spec) const {
    declare(spec);
    return std::move(spec);
  }
  // The options the params say; members not bound keep `base`'s values.
  T read(const Params& params, T base = {}) const {
    for (const auto& r : readers_) r(params, base);
    return base;
  }

 private:
  template <class M>
  static void declare_one(NodeSpec& s, const std::string& name, const M& def, const std::string& doc, std::optional<double> min,
                          std::optional<double> max) {
    if constexpr (std::is_same_v<M, bool>) s.param_bool(name, def, doc);
    else if constexpr (std::is_floating_point_v<M>) s.param_float(name, double(def), doc, min, max);
    else if constexpr (std::is_integral_v<M>) s.param_int(name, int64_t(def), doc, min, max);
    else if constexpr (std::is_same_v<M, std::string>) s.param_string(name, def, doc);
    else if constexpr (std::is_same_v<M, std::vector<double>>) s.param_floats(name, def, doc);
    else if constexpr (std::is_same_v<M, std::vector<std::string>>) s.param_strings(name, def, doc);
    else static_assert(sizeof(M) == 0, "ParamBinding: no param kind for this member type");
  }
  template <class M>
  static void read_one(const Params& p, const std::string& name, M& out) {
    if constexpr (std::is_same_v<M, bool>) out = p.get_bool(name);
    else if constexpr (std::is_floating_point_v<M>) out = M(p.get_float(name));
    else if constexpr (std::is_integral_v<M>) out = M(p.get_int(name));
    else if constexpr (std::is_same_v<M, std::string>) out = p.get_string(name);
    else if constexpr (std::is_same_v<M, std::vector<double>>) out = p.get_floats(name);
    else if constexpr (std::is_same_v<M, std::vector<std::string>>) out = p.get_strings(name);
  }

  std::vector<std::function<void(NodeSpec&, const T&)>> declarations_;
  std::vector<std::function<void(const Params&, T&)>> readers_;
};

}  // namespace furrow
