#pragma once
// The registry of node types and value types, built-in and from plugins.
// Registering is one line per type (FURROW_NODE / FURROW_VALUE_TYPE); each
// shared object keeps its own list of registrations and hands it over from a
// single entry point, so a plugin registers nothing until the engine has
// checked its ABI version.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/api/node.h"
#include "graph/api/value.h"

namespace furrow {

class Registry {
 public:
  static Registry& global();

  void add_node(NodeType t);             // throws on a duplicate type name
  void add_value_type(ValueTypeInfo t);  // throws on a duplicate type name
  void add_library_version(const std::string& name, const std::string& version);

  const NodeType* find_node(const std::string& type) const;
  // Knows "seq<T>" for every registered T.
  bool has_value_type(const std::string& name) const;
  std::vector<const NodeType*> nodes() const;  // sorted by type name
  // Every node type name, those of modules not loaded yet included (for
  // "did you mean"), without loading them.
  std::vector<std::string> node_type_names() const;
  std::map<std::string, std::string> library_versions() const;

  ValuePtr deserialize(const std::string& type, uint32_t version, BinaryReader& r) const;

  // A module of built-in types loaded only when first needed: loading
  // libtorch for the learning stages costs about 0.7 s and 160 MB, which a
  // graph without them (and validate, explain, a warm rerun) should not pay.
  // `load` registers the module's types (a dlopen); find_node,
  // has_value_type, deserialize and value_type_version call it for a name the
  // module declares, once, and nodes() for all modules. The names declared
  // here must be what the module registers (a test checks).
  void add_lazy_module(std::string name, std::vector<std::string> node_types, std::vector<std::string> value_types,
                       std::function<void()> load);
  // Loads the lazy module of this name (once); throws for a name no module has.
  void load_module(const std::string& name) const;
  // Loads every lazy module not loaded yet (listing every type: furrow nodes).
  void load_lazy_modules() const;
  // The modules loaded so far, by name.
  std::vector<std::string> loaded_modules() const;
  // While a plugin registers, the node types it adds are attributed to it.
  void set_loading_origin(const std::string& origin);
  uint32_t value_type_version(const std::string& type) const;

 private:
  Registry() = default;
  struct LazyModule {
    std::string name;
    std::vector<std::string> node_types, value_types;
    std::function<void()> load;
    std::mutex loading;  // one loader at a time; a failed load may be tried again
    bool loaded = false;
  };
  // Loads the module that declares this node (or value) type, if any and not loaded.
  void load_module_for(const std::string& node_type, const std::string& value_type) const;
  void load_module(LazyModule& m) const;

  mutable std::mutex mu_;
  std::vector<std::unique_ptr<LazyModule>> lazy_;
  std::map<std::string, std::unique_ptr<NodeType>> nodes_;
  std::map<std::string, ValueTypeInfo> values_;
  std::map<std::string, std::string> libs_;
  std::string loading_origin_;
};

// "seq<T>" helpers.
std::string seq_type(const std::string& elem);
bool is_seq_type(const std::string& t);
std::string seq_elem_type(const std::string& t);  // "" if not a sequence
// Whether an output of type `got` may feed an input declared `want`.
bool type_accepts(const std::string& want, const std::string& got);

// ---- per-shared-object registration lists ----
struct ModuleRegistrations {
  std::vector<std::function<void(Registry&)>> fns;
};
// Hidden visibility: every shared object (engine, built-in nodes, each plugin)
// gets its own list.
__attribute__((visibility("hidden"))) inline ModuleRegistrations& module_registrations() {
  static ModuleRegistrations m;
  return m;
}
inline void register_this_module(Registry& r) {
  for (auto& f : module_registrations().fns) f(r);
}

template <class T>
NodeType make_node_type(std::string origin = "builtin") {
  return NodeType{T::describe(), [] { return std::unique_ptr<Node>(new T()); }, std::move(origin)};
}

}  // namespace furrow

#define FURROW_CONCAT_INNER(a, b) a##b
#define FURROW_CONCAT(a, b) FURROW_CONCAT_INNER(a, b)

// Registers a node class (with static describe() and compute()).
#define FURROW_NODE(T)                                                                              \
  static const bool FURROW_CONCAT(furrow_registered_node_, __LINE__) =                              \
      (::furrow::module_registrations().fns.push_back(                                              \
           [](::furrow::Registry& r) { r.add_node(::furrow::make_node_type<T>()); }),               \
       true)

// Registers a value type from a function returning its ValueTypeInfo.
#define FURROW_VALUE_TYPE(info_fn)                                                                  \
  static const bool FURROW_CONCAT(furrow_registered_type_, __LINE__) =                              \
      (::furrow::module_registrations().fns.push_back([](::furrow::Registry& r) { r.add_value_type(info_fn()); }), \
       true)

// Records a library version shown in run.json.
#define FURROW_LIBRARY_VERSION(name, version)                                                       \
  static const bool FURROW_CONCAT(furrow_registered_lib_, __LINE__) =                               \
      (::furrow::module_registrations().fns.push_back(                                              \
           [](::furrow::Registry& r) { r.add_library_version(name, version); }),                    \
       true)
