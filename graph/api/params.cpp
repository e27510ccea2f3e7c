#include "graph/api/params.h"

#include <cmath>

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace furrow {

const char* param_kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::Bool: return "bool";
    case ParamKind::Int: return "int";
    case ParamKind::Float: return "float";
    case ParamKind::String: return "string";
    case ParamKind::Choice: return "choice";
    case ParamKind::Path: return "path";
    case ParamKind::FloatList: return "float list";
    case ParamKind::StringList: return "string list";
  }
  return "?";
}

std::string param_value_text(const ParamValue& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return fmt::format("{}", d); }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::vector<double>& l) const { return fmt::format("[{}]", fmt::join(l, ", ")); }
    std::string operator()(const std::vector<std::string>& l) const { return fmt::format("[{}]", fmt::join(l, ", ")); }
  };
  return std::visit(V{}, v);
}

std::string ParamSpec::check(const ParamValue& v) const {
  auto in_range = [&](double x) -> std::string {
    // NaN compares false with every bound, so it passed them all (a map of NaN, exit 0).
    if (!std::isfinite(x)) return fmt::format("{} is not a finite number", x);
    if (min && x < *min) return fmt::format("{} is below the minimum {}", x, *min);
    if (max && x > *max) return fmt::format("{} is above the maximum {}", x, *max);
    return {};
  };
  switch (kind) {
    case ParamKind::Int: return in_range(static_cast<double>(std::get<int64_t>(v)));
    case ParamKind::Float: return in_range(std::get<double>(v));
    case ParamKind::FloatList:
      for (double x : std::get<std::vector<double>>(v))
        if (auto e = in_range(x); !e.empty()) return e;
      return {};
    case ParamKind::Choice: {
      const auto& s = std::get<std::string>(v);
      if (std::find(choices.begin(), choices.end(), s) == choices.end())
        return fmt::format("'{}' is not one of: {}", s, fmt::join(choices, ", "));
      return {};
    }
    case ParamKind::StringList:
      if (choices.empty()) return {};
      for (const auto& s : std::get<std::vector<std::string>>(v))
        if (std::find(choices.begin(), choices.end(), s) == choices.end())
          return fmt::format("'{}' is not one of: {}", s, fmt::join(choices, ", "));
      return {};
    default: return {};
  }
}

const ParamValue& Params::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("no param '" + name + "'");
  return it->second;
}

double Params::get_float(const std::string& n) const {
  const auto& v = get(n);
  if (auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

void hash_param_value(Hasher& h, const ParamValue& v) {
  h.add(static_cast<uint64_t>(v.index()));
  std::visit([&](const auto& x) {
    using T = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
      h.add(static_cast<uint64_t>(x.size()));
      for (const auto& e : x) h.add(e);
    } else {
      h.add(x);
    }
  }, v);
}

}  // namespace furrow
