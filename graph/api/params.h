#pragma once
// Typed node parameters: a spec (kind, default, range or choices, doc) and
// the resolved values a node instance computes with.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "graph/api/hash.h"

namespace furrow {

enum class ParamKind { Bool, Int, Float, String, Choice, Path, FloatList, StringList };

const char* param_kind_name(ParamKind k);

using ParamValue = std::variant<bool, int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

std::string param_value_text(const ParamValue& v);  // YAML-ish text, for messages

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Float;
  std::optional<ParamValue> default_value;  // none: the param is required
  std::optional<double> min, max;           // Int and Float (inclusive)
  std::vector<std::string> choices;         // Choice; StringList: what each entry may be (empty: anything)
  std::string doc;
  // Path params naming an input file: its content goes into the cache key.
  bool input_file = false;
  // False: at its default the param stays out of the cache key, so that a
  // param added to a node whose result it leaves alone at that value keeps
  // every key made before it (NodeSpec::ranks_param).
  bool keyed_at_default = true;

  // Checks a value of the right variant against range/choices; returns an
  // error message or empty.
  std::string check(const ParamValue& v) const;
};

class Params {
 public:
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const ParamValue& get(const std::string& name) const;
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  const std::map<std::string, ParamValue>& all() const { return values_; }

  bool get_bool(const std::string& n) const { return std::get<bool>(get(n)); }
  int64_t get_int(const std::string& n) const { return std::get<int64_t>(get(n)); }
  double get_float(const std::string& n) const;  // accepts Int too
  const std::string& get_string(const std::string& n) const { return std::get<std::string>(get(n)); }
  const std::vector<double>& get_floats(const std::string& n) const { return std::get<std::vector<double>>(get(n)); }
  const std::vector<std::string>& get_strings(const std::string& n) const { return std::get<std::vector<std::string>>(get(n)); }

 private:
  std::map<std::string, ParamValue> values_;
};

void hash_param_value(Hasher& h, const ParamValue& v);

}  // namespace furrow
