#include "graph/api/registry.h"

#include <fmt/format.h>

#include <algorithm>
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

void Registry::add_lazy_module(std::string name, std::vector<std::string> node_types, std::vector<std::string> value_types,
                               std::function<void()> load) {
  auto m = std::make_unique<LazyModule>();
  m->name = std::move(name), m->node_types = std::move(node_types), m->value_types = std::move(value_types), m->load = std::move(load);
  std::lock_guard<std::mutex> lk(mu_);
  lazy_.push_back(std::move(m));
}

// The registry's own lock is not held while a module loads: its
// registrations take it.
void Registry::load_module(LazyModule& m) const {
  std::lock_guard<std::mutex> once(m.loading);
  if (m.loaded) return;
  try {
    m.load();
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("Furrow's {} module could not be loaded: {}", m.name, e.what()));
  }
  m.loaded = true;
}

void Registry::load_module_for(const std::string& node_type, const std::string& value_type) const {
  LazyModule* found = nullptr;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (auto& m : lazy_) {
      const auto& names = node_type.empty() ? m->value_types : m->node_types;
      const std::string& want = node_type.empty() ? value_type : node_type;
      if (std::find(names.begin(), names.end(), want) != names.end()) found = m.get();
    }
  }
  if (found) load_module(*found);
}

void Registry::load_module(const std::string& name) const {
  LazyModule* found = nullptr;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (auto& m : lazy_)
      if (m->name == name) found = m.get();
  }
  if (!found) throw std::runtime_error(fmt::format("Furrow has no module named '{}'", name));
  load_module(*found);
}

void Registry::load_lazy_modules() const {
  std::vector<LazyModule*> all;
  {
    std::lock_guard<std::mutex> lk(mu_);
    for (auto& m : lazy_) all.push_back(m.get());
  }
  for (auto* m : all) load_module(*m);
}

std::vector<std::string> Registry::loaded_modules() const {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<std::string> out;
  for (auto& m : lazy_)
    if (m->loaded) out.push_back(m->name);
  return out;
}

const NodeType* Registry::find_node(const std::string& type) const {
  for (int attempt = 0; attempt < 2; ++attempt) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      if (auto it = nodes_.find(type); it != nodes_.end()) return it->second.get();
    }
    if (attempt == 0) load_module_for(type, "");
  }
  return nullptr;
}

bool Registry::has_value_type(const std::string& name) const {
  if (name == "any") return true;
  if (is_seq_type(name)) return has_value_type(seq_elem_type(name));
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (values_.count(name)) return true;
  }
  load_module_for("", name);
  std::lock_guard<std::mutex> lk(mu_);
  return values_.count(name) > 0;
}

std::vector<const NodeType*> Registry::nodes() const {
  load_lazy_modules();
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<const NodeType*> out;
  for (auto& [_, t] : nodes_) out.push_back(t.get());
  return out;
}

std::vector<std::string> Registry::node_type_names() const {
  std::lock_guard<std::mutex> lk(mu_);
  std::vector<std::string> out;
  for (auto& [name, _] : nodes_) out.push_back(name);
  for (auto& m : lazy_)
    if (!m->loaded) out.insert(out.end(), m->node_types.begin(), m->node_types.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::map<std::string, std::string> Registry::library_versions() const {
  std::lock_guard<std::mutex> lk(mu_);
  return libs_;
}

uint32_t Registry::value_type_version(const std::string& type) const {
  std::string base = is_seq_type(type) ? "seq" : type;
  has_value_type(base);  // loads the module that declares it
  std::lock_guard<std::mutex> lk(mu_);
  auto it = values_.find(base);
  if (it == values_.end()) throw std::runtime_error(fmt::format("unknown value type '{}'", type));
  return it->second.version;
}

ValuePtr Registry::deserialize(const std::string& type, uint32_t version, BinaryReader& r) const {
  std::string base = is_seq_type(type) ? "seq" : type;
  has_value_type(base);  // loads the module that declares it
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
