#include "graph/registry.h"

#include <fmt/format.h>

#include <stdexcept>

namespace furrow {

void register_engine_module(Registry& r);  // engine_module.cpp

Registry& Registry::global() {
  static Registry* r = [] {
    auto* reg = new Registry();
    register_engine_module(*reg);
    return reg;
  }();
  return *r;
}

void Registry::add_node(NodeType t) {
  std::lock_guard<std::mutex> lk(mu_);
  const std::string name = t.spec.type();
  if (!loading_origin_.empty()) t.origin = loading_origin_;
  if (nodes_.count(name))
    throw std::runtime_error(fmt::format("node type '{}' is registered twice ({} and {})", name,
                                         nodes_.at(name)->origin, t.origin));
  nodes_[name] = std::make_unique<NodeType>(std::move(t));
}

void Registry::set_loading_origin(const std::string& origin) {
  std::lock_guard<std::mutex> lk(mu_);
  loading_origin_ = origin;
}

void Registry::add_value_type(ValueTypeInfo t) {
  std::lock_guard<std::mutex> lk(mu_);
  if (values_.count(t.name)) throw std::runtime_error(fmt::format("value type '{}' is registered twice", t.name));
  values_[t.name] = std::move(t);
}

void Registry::add_library_version(const std::string& name, const std::string& version) {
  std::lock_guard<std::mutex> lk(mu_);
  libs_[name] = version;
}

const NodeType* Registry::find_node(const std::string& type) const {
  std::lock_guard<std::mutex> lk(mu_);
  auto it = nodes_.find(type);
  return it == nodes_.end() ? nullptr : it->second.get();
}

bool Registry::has_value_type(const std::string& name) const {
  if (name == "any") return true;
  if (is_seq_type(name)) return has_value_type(seq_elem_type(name));
  std::lock_guard<std::mutex> lk(mu_);
  return values_.count(name) > 0;
}

std::vector<const NodeType*> Registry::nodes() const {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<const NodeType*> out;
  for (auto& [_, t] : nodes_) out.push_back(t.get());
  return out;
}

std::vector<std::string> Registry::node_type_names() const {
  std::vector<std::string> out;
  for (auto* t : nodes()) out.push_back(t->spec.type());
  return out;
}

std::map<std::string, std::string> Registry::library_versions() const {
  std::lock_guard<std::mutex> lk(mu_);
  return libs_;
}

uint32_t Registry::value_type_version(const std::string& type) const {
  std::string base = is_seq_type(type) ? "seq" : type;
  std::lock_guard<std::mutex> lk(mu_);
  auto it = values_.find(base);
  if (it == values_.end()) throw std::runtime_error(fmt::format("unknown value type '{}'", type));
  return it->second.version;
}

ValuePtr Registry::deserialize(const std::string& type, uint32_t version, BinaryReader& r) const {
  std::string base = is_seq_type(type) ? "seq" : type;
  Deserializer d;
  {
    std::lock_guard<std::mutex> lk(mu_);
    auto it = values_.find(base);
    if (it == values_.end())
      throw std::runtime_error(fmt::format("unknown value type '{}' (is its plugin loaded?)", type));
    if (version > it->second.version)
      throw CorruptData(fmt::format("value type '{}' version {} is newer than this furrow's {}", type, version,
                                    it->second.version));
    d = it->second.deserialize;
  }
  return d(r, version);
}

std::string seq_type(const std::string& elem) { return "seq<" + elem + ">"; }
bool is_seq_type(const std::string& t) { return t.size() > 5 && t.compare(0, 4, "seq<") == 0 && t.back() == '>'; }
std::string seq_elem_type(const std::string& t) { return is_seq_type(t) ? t.substr(4, t.size() - 5) : std::string(); }

bool type_accepts(const std::string& want, const std::string& got) {
  if (want == "any" || got == "any" || want == got) return true;  // "any" outputs are checked at run time
  if (is_seq_type(want) && is_seq_type(got)) return type_accepts(seq_elem_type(want), seq_elem_type(got));
  return false;
}

std::string describe_type_mismatch(const std::string& node, const std::string& port, const std::string& want,
                                   const std::string& got) {
  return fmt::format("node '{}': input '{}' holds a {} value, not the {} the node expected", node, port, got, want);
}

}  // namespace furrow
