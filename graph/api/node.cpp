#include "graph/api/node.h"

#include <stdexcept>

namespace furrow {

NodeSpec& NodeSpec::input(std::string name, std::string type, std::string doc, bool optional) {
  inputs_.push_back(PortSpec{std::move(name), std::move(type), std::move(doc), optional});
  return *this;
}
NodeSpec& NodeSpec::holds_whole_sequence(const std::string& name, std::string why) {
  for (auto& p : inputs_)
    if (p.name == name) {
      if (p.type.rfind("seq<", 0) != 0) throw std::logic_error(type_ + ": holds_whole_sequence on '" + name + "', which is " + p.type);
      p.holds_whole = std::move(why);
      return *this;
    }
  throw std::logic_error(type_ + ": holds_whole_sequence on undeclared input '" + name + "'");
}
NodeSpec& NodeSpec::named_inputs(std::string type, std::string doc) {
  named_inputs_ = PortSpec{"<name>", std::move(type), std::move(doc), true};
  return *this;
}
NodeSpec& NodeSpec::output(std::string name, std::string type, std::string doc) {
  outputs_.push_back(PortSpec{std::move(name), std::move(type), std::move(doc), false});
  return *this;
}
NodeSpec& NodeSpec::param(ParamSpec p) {
  if (find_param(p.name)) throw std::logic_error("param '" + p.name + "' declared twice on " + type_);
  params_.push_back(std::move(p));
  return *this;
}
NodeSpec& NodeSpec::param_bool(std::string name, bool def, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::Bool; p.default_value = def; p.doc = std::move(doc);
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_int(std::string name, int64_t def, std::string doc, std::optional<double> min, std::optional<double> max) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::Int; p.default_value = def; p.doc = std::move(doc);
  p.min = min; p.max = max;
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_float(std::string name, double def, std::string doc, std::optional<double> min, std::optional<double> max) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::Float; p.default_value = def; p.doc = std::move(doc);
  p.min = min; p.max = max;
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_string(std::string name, std::string def, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::String; p.default_value = std::move(def); p.doc = std::move(doc);
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::Choice; p.default_value = std::move(def);
  p.choices = std::move(choices); p.doc = std::move(doc);
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_path(std::string name, std::optional<std::string> def, std::string doc, bool input_file) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::Path; p.doc = std::move(doc); p.input_file = input_file;
  if (def) p.default_value = *def;
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_floats(std::string name, std::vector<double> def, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::FloatList; p.default_value = std::move(def); p.doc = std::move(doc);
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_strings(std::string name, std::vector<std::string> def, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::StringList; p.default_value = std::move(def); p.doc = std::move(doc);
  return param(std::move(p));
}
NodeSpec& NodeSpec::param_choices(std::string name, std::vector<std::string> def, std::vector<std::string> choices, std::string doc) {
  ParamSpec p; p.name = std::move(name); p.kind = ParamKind::StringList; p.default_value = std::move(def);
  p.choices = std::move(choices); p.doc = std::move(doc);
  return param(std::move(p));
}

const PortSpec* NodeSpec::find_input(const std::string& n) const {
  for (auto& p : inputs_) if (p.name == n) return &p;
  return named_inputs_ ? &*named_inputs_ : nullptr;
}
const PortSpec* NodeSpec::find_output(const std::string& n) const {
  for (auto& p : outputs_) if (p.name == n) return &p;
  return nullptr;
}
NodeSpec& NodeSpec::ranks_param(std::string name, std::string doc, int64_t max) {
  if (!ranks_param_.empty()) throw std::logic_error("two ranks params declared on " + type_);
  ParamSpec p;
  p.name = name;
  p.kind = ParamKind::Int;
  p.default_value = int64_t(1);
  p.min = 1;
  p.max = double(max);
  p.doc = std::move(doc);
  p.keyed_at_default = false;
  ranks_param_ = std::move(name);
  return param(std::move(p));
}

const ParamSpec* NodeSpec::find_param(const std::string& n) const {
  for (auto& p : params_) if (p.name == n) return &p;
  return nullptr;
}

}  // namespace furrow
