#include "graph/load/yaml_params.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <filesystem>

namespace fs = std::filesystem;

namespace furrow {

SourceLoc loc_of(const std::string& file, const YAML::Node& n) {
  auto m = n.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

void check_keys(const std::string& file, const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& what,
                Diagnostics& d) {
  for (auto kv : map) {
    const std::string k = kv.first.as<std::string>("");
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      d.error(loc_of(file, kv.first), fmt::format("{}: unknown key '{}'{}", what, k, did_you_mean(k, allowed)));
  }
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

namespace {

// A conversion's outcome: the value, or what is wrong with the YAML.
struct Converted {
  std::optional<ParamValue> value;
  std::string error;
};
Converted wrong(const char* kind, const YAML::Node& n) { return {std::nullopt, fmt::format("expects {}, got '{}'", kind, scalar_text(n))}; }

Converted scalar_value(const ParamSpec& p, const YAML::Node& n) {
  switch (p.kind) {
    case ParamKind::Bool: {
      bool b;
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) return wrong("true or false", n);
      return {b, ""};
    }
    case ParamKind::Int: {
      if (!n.IsScalar()) return wrong("an integer", n);
      int64_t i;
      if (!YAML::convert<int64_t>::decode(n, i)) {
        double d;  // accept 3.0 but not 3.5
        if (YAML::convert<double>::decode(n, d) && d == double(int64_t(d))) i = int64_t(d);
        else return wrong("an integer", n);
      }
      return {i, ""};
    }
    case ParamKind::Float: {
      double d;
      if (!n.IsScalar() || !YAML::convert<double>::decode(n, d)) return wrong("a number", n);
      return {d, ""};
    }
    default:  // String, Choice
      if (!n.IsScalar()) return wrong("a string", n);
      return {n.Scalar(), ""};
  }
}

// Relative paths are relative to the file that wrote them.
Converted path_value(const ParamSpec& p, const YAML::Node& n, const SourceLoc& at) {
  if (!n.IsScalar()) return wrong("a path", n);
  fs::path path = n.Scalar();
  // A required path left empty (often a var nobody set) names no file;
  // said here, not later as "unknown mesh format ''".
  if (path.empty() && !p.default_value) return {std::nullopt, "is required and empty (set it, or the var that fills it)"};
  if (!path.empty() && path.is_relative() && at.line > 0) path = fs::absolute(at.file).parent_path() / path;
  return {path.empty() ? std::string() : path.lexically_normal().string(), ""};
}

Converted float_list(const YAML::Node& n) {
  std::vector<double> l;
  auto one = [&](const YAML::Node& e) {
    double d;
    if (!e.IsScalar() || !YAML::convert<double>::decode(e, d)) return false;
    l.push_back(d);
    return true;
  };
  if (n.IsSequence()) {
    for (auto e : n)
      if (!one(e)) return wrong("a list of numbers", n);
  } else if (!one(n)) {
    return wrong("a list of numbers", n);
  }
  return {l, ""};
}

Converted string_list(const ParamSpec& p, const YAML::Node& n) {
  std::vector<std::string> l;
  if (n.IsSequence()) {
    for (auto e : n) l.push_back(scalar_text(e));
  } else if (n.IsScalar()) {
    l.push_back(n.Scalar());
  } else if (n.IsMap() && p.choices.empty()) {
    // A map is its entries as key=value, in order: `{forehead: 1.5}` means
    // what `[forehead=1.5]` does, for params of named values (not for a
    // list of choices, whose entries are names alone).
    for (auto kv : n) l.push_back(scalar_text(kv.first) + "=" + scalar_text(kv.second));
  } else {
    return wrong("a list of strings", n);
  }
  return {l, ""};
}

Converted converted(const ParamSpec& p, const YAML::Node& n, const SourceLoc& at) {
  switch (p.kind) {
    case ParamKind::Path: return path_value(p, n, at);
    case ParamKind::FloatList: return float_list(n);
    case ParamKind::StringList: return string_list(p, n);
    default: return scalar_value(p, n);
  }
}

}  // namespace

std::optional<ParamValue> param_from_yaml(const ParamSpec& p, const YAML::Node& n, const SourceLoc& at, const std::string& who,
                                          Diagnostics& d) {
  Converted c;
  try {
    c = converted(p, n, at);
  } catch (const YAML::Exception&) {
    c = wrong(param_kind_name(p.kind), n);
  }
  if (c.value)
    if (auto err = p.check(*c.value); !err.empty()) c = {std::nullopt, err};
  if (!c.value) d.error(at, fmt::format("{}: param '{}' {}", who, p.name, c.error));
  return c.value;
}

}  // namespace furrow

namespace furrow {

void check_duplicate_keys(const std::string& file, const YAML::Node& root, Diagnostics& d) {
  // The loader bounds a file's nodes with its aliases expanded before this
  // walk (expands_past), so walking every alias's copy costs no more.
  std::vector<YAML::Node> todo{root};
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (n.IsSequence())
      for (const auto& e : n) todo.push_back(e);
    if (!n.IsMap()) continue;
    std::map<std::string, int> first_line;
    for (const auto& kv : n) {
      todo.push_back(kv.second);
      if (!kv.first.IsScalar()) continue;
      const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
      if (!fresh)
        d.error(loc_of(file, kv.first), fmt::format("'{}' is given twice in one mapping (first at line {}): YAML keys are unique",
                                                    kv.first.Scalar(), it->second));
    }
  }
}

}  // namespace furrow
