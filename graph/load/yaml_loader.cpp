// Loads a graph file: vars with ${name} substitution, include under a prefix,
// nodes, outputs and sweep; applies --set overrides; types params against the
// registry. Collects every problem before throwing.
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <set>
#include <yaml-cpp/yaml.h>

#include "graph/api/registry.h"
#include "graph/load/graph_def.h"
#include "graph/load/picture_chain.h"
#include "graph/load/yaml_params.h"
#include "graph/load/yaml_resources.h"
#include "graph/load/yaml_sweep.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
// The tag a var's null value carries where it fills a param (see type_params).
constexpr const char* kVarLeftNull = "!furrow-var-left-null";
}  // namespace

namespace {

// m[k], or an undefined (but valid) node: yaml-cpp throws when a missing
// child is assigned to another node.
YAML::Node child(const YAML::Node& m, const char* k) {
  if (m.IsMap())
    if (auto c = m[k]) return c;
  return YAML::Node(YAML::NodeType::Undefined);
}

const std::vector<std::string> kTopKeys{"vars", "include", "defaults", "nodes", "outputs", "sweep", "doc"};
const std::vector<std::string> kNodeKeys{"type", "params", "in", "foreach", "resources", "doc"};
const std::vector<std::string> kIncludeKeys{"file", "vars", "in", "defaults"};
const std::vector<std::string> kOutputKeys{"from", "file", "metrics_prefix", "export", "optional", "picture"};

struct ParsedFile {
  std::string path;  // as opened
  fs::path dir;
  YAML::Node root;
};

using Scope = std::map<std::string, YAML::Node>;
// Sets m[k] = v without YAML::Node's assignment, which would rewrite the
// node that m[k] shares with every copy of it (its parsed file, the
// including files' scopes), not just this entry.
template <class Map, class V>
void put(Map& m, const std::string& k, V v) {
  m.erase(k);
  m.emplace(k, std::move(v));
}
// A var's value with the folder of the file whose scope holds it (a !path
// var declared further down is anchored there).
struct AmbientVar {
  YAML::Node value;
  fs::path dir;
  SourceLoc written;  // where its value was written (an error in it points there)
};
// Where each var's value in a scope was written: its declaration, an
// including file's vars: entry, a file further up or --set.
using Origins = std::map<std::string, SourceLoc>;
using Ambient = std::map<std::string, AmbientVar>;
using TypeDefaults = std::map<std::string, std::map<std::string, std::pair<YAML::Node, SourceLoc>>>;  // type -> param -> value
using ParamOverrides = std::map<std::string, std::map<std::string, std::pair<YAML::Node, SourceLoc>>>;  // node id -> param -> value, where set

// One outputs: entry, `name: node.port` or `name: {from:, file:, ...}`:
// unknown keys, an export: that is not true or false and a missing from:
// reported; returns from: (null when missing) and sets `exported`. Shared by
// a top file's outputs and an included file's interface.
YAML::Node output_from(const ParsedFile& f, const std::string& name, const YAML::Node& value, Diagnostics& d, bool& exported) {
  YAML::Node from;
  exported = true;
  if (value.IsScalar()) from.reset(value);
  else if (value.IsMap()) {
    check_keys(f.path, value, kOutputKeys, fmt::format("output '{}'", name), d);
    from.reset(child(value, "from"));
    if (auto ex = child(value, "export"); ex && !YAML::convert<bool>::decode(ex, exported))
      d.error(loc_of(f.path, ex), fmt::format("output '{}': export: is true or false", name));
  }
  if (!from || !from.IsScalar()) {
    d.error(loc_of(f.path, value), fmt::format("output '{}': needs from: node.port", name));
    return YAML::Node(YAML::NodeType::Undefined);
  }
  return from;
}

// YAML aliases let a few hundred bytes stand for billions of nodes ("a: &a
// [x, x, ...]", "b: &b [*a, *a, ...]", ...), and the loader copies what it
// substitutes into. Without aliases a file has at most a node per two bytes
// (a flow list of one-character scalars), so a file may expand to that many
// nodes, and at least this many: a generated graph of 40000 nodes (2 MB,
// 280000 nodes) loads, a bomb's expansion stays proportional to its size.
constexpr size_t kMaxExpandedNodes = 20000;

// Whether `root`, with every alias expanded, has more than `limit` nodes.
// Counts with its own stack and stops at the limit, so it costs at most
// `limit` steps whatever the file.
bool expands_past(const YAML::Node& root, size_t limit) {
  std::vector<YAML::Node> todo{root};
  size_t seen = 0;
  while (!todo.empty()) {
    YAML::Node n = todo.back();
    todo.pop_back();
    if (++seen > limit) return true;
    if (n.IsSequence())
      for (auto e : n) todo.push_back(e);
    else if (n.IsMap())
      for (auto kv : n) {
        todo.push_back(kv.first);
        todo.push_back(kv.second);
      }
  }
  return false;
}

// How many nodes `root` has with its aliases expanded, counted up to `limit`.
size_t expanded_size(const YAML::Node& root, size_t limit) {
  std::vector<YAML::Node> todo{root};
  size_t seen = 0;
  while (!todo.empty() && seen < limit) {
    YAML::Node n = todo.back();
    todo.pop_back();
    ++seen;
    if (n.IsSequence())
      for (auto e : n) todo.push_back(e);
    else if (n.IsMap())
      for (auto kv : n) todo.push_back(kv.second);
  }
  return seen;
}

// Nodes that substituting vars may make in one graph (includes and sweep
// variants together): this many plus one per byte of the files read. The
// bundled graphs make 6 (the tour) to 273 (the demo); a generated graph
// makes about one per param it sets through a var, a few bytes each.
constexpr size_t kSubstitutedNodesFloor = 20000;

const char* const kOutputsShape = "outputs: must map a name to node.port or {from, file, metrics_prefix, export, optional, picture}";

class Loader {
 public:
  Loader(Diagnostics& d) : d_(d) {}

  const ParsedFile* parse(const std::string& path, const SourceLoc& from) {
    auto it = files_.find(path);
    if (it != files_.end()) return &it->second;
    const SourceLoc where = from.line ? from : SourceLoc{path, 0, 0};
    const std::string what = from.line ? fmt::format("include '{}'", path) : fmt::format("graph file '{}'", path);
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st)) {
      d_.error(where, what + " not found");
      return nullptr;
    }
    if (!fs::is_regular_file(st)) {
      d_.error(where, what + (fs::is_directory(st) ? " is a folder, not a graph file" : " is not a regular file"));
      return nullptr;
    }
    if (std::ifstream probe(path); !probe) {
      d_.error(where, fmt::format("{} cannot be read: {}", what, std::strerror(errno)));
      return nullptr;
    }
    ParsedFile f;
    f.path = path;
    f.dir = fs::absolute(path).parent_path();
    try {
      f.root = YAML::LoadFile(path);
      file_hash_.add(path).add_file_content(path);
    } catch (const YAML::Exception& e) {
      d_.error({path, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
      return nullptr;
    }
    const size_t bytes = fs::file_size(path, ec);
    bytes_read_ += bytes;
    const size_t limit = std::max<size_t>(kMaxExpandedNodes, bytes / 2);
    if (expands_past(f.root, limit)) {
      d_.error({path, 1, 1}, fmt::format("the file expands to more than {} YAML nodes through its aliases (aliases of aliases?)", limit));
      return nullptr;
    }
    if (f.root.IsNull()) f.root = YAML::Node(YAML::NodeType::Map);
    if (!f.root.IsMap()) {
      d_.error(loc_of(path, f.root), "a graph file is a mapping with vars:, include:, nodes:, outputs:, sweep:");
      return nullptr;
    }
    check_keys(path, f.root, kTopKeys, "top level", d_);
    check_duplicate_keys(path, f.root, d_);
    return &files_.emplace(path, std::move(f)).first->second;
  }

  // A var declared `!path` holds a path relative to the file that wrote its
  // value (its own default: the declaring file; an include's vars: entry or
  // an inherited value: the including file; --set: the working folder), made
  // absolute there, so `../shared/data` means the same wherever it is used.
  static bool is_path_var(const YAML::Node& declared) { return declared.Tag() == "!path"; }
  static YAML::Node anchored(const YAML::Node& value, const fs::path& dir) {
    if (!value.IsScalar() || value.Scalar().empty()) return value;
    const fs::path p = value.Scalar();
    if (p.is_absolute()) return value;
    return YAML::Node((dir / p).lexically_normal().string());
  }
  // The file's vars declared `!path`.
  static std::set<std::string> path_vars(const ParsedFile& f) {
    std::set<std::string> out;
    if (auto dv = f.root["vars"]; dv && dv.IsMap())
      for (auto kv : dv)
        if (is_path_var(kv.second)) out.insert(kv.first.as<std::string>(""));
    return out;
  }

  // Resolves a file's vars: defaults from its vars: block, `overrides` win.
  Scope resolve_vars(const ParsedFile& f, const Scope& overrides) {
    Scope out = overrides;
    std::map<std::string, YAML::Node> raw;
    if (auto v = f.root["vars"]) {
      if (!v.IsMap()) d_.error(loc_of(f.path, v), "vars: must be a mapping of name: value");
      else
        for (auto kv : v) {
          // put, not raw[k] = v: Node's assignment would rewrite the first
          // value's node in the parsed file (a second 'a:' turned an
          // anchored list into a cycle of aliases, found by fuzz_graph).
          const std::string name = kv.first.as<std::string>("");
          put(raw, name, kv.second);
        }
    }
    std::set<std::string> busy;
    std::function<std::optional<YAML::Node>(const std::string&, const SourceLoc&)> lookup;
    lookup = [&](const std::string& name, const SourceLoc& at) -> std::optional<YAML::Node> {
      if (auto it = out.find(name); it != out.end()) return it->second;
      auto r = raw.find(name);
      if (r == raw.end()) return std::nullopt;
      if (busy.count(name)) {
        d_.error(at, fmt::format("var '{}' refers to itself", name));
        return YAML::Node();
      }
      busy.insert(name);
      YAML::Node value = subst(r->second, f.path, lookup);
      if (is_path_var(r->second)) value = anchored(value, f.dir);
      busy.erase(name);
      put(out, name, value);
      return value;
    };
    for (auto& [name, node] : raw) lookup(name, loc_of(f.path, node));
    return out;
  }

  using Lookup = std::function<std::optional<YAML::Node>(const std::string&, const SourceLoc&)>;

  // Substitutes ${name} and ${env:NAME} in every scalar of `n`, into a copy
  // (callers assign to what they get: a shared node would be rewritten in
  // the parsed file); what is copied counts against the budget (spend()).
  YAML::Node subst(const YAML::Node& n, const std::string& file, const Lookup& lookup) {
    if (n.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (auto e : n) {
        if (!spend(1, file)) return out;
        out.push_back(subst(e, file, lookup));
      }
      return out;
    }
    if (n.IsMap()) {
      YAML::Node out(YAML::NodeType::Map);
      for (auto kv : n) {
        if (!spend(1, file)) return out;
        out[kv.first.Scalar()] = subst(kv.second, file, lookup);
      }
      return out;
    }
    if (!n.IsScalar() || n.Scalar().find("${") == std::string::npos) return n;
    const std::string& s = n.Scalar();
    SourceLoc at = loc_of(file, n);
    auto value_of = [&](const std::string& name) -> std::optional<YAML::Node> {
      if (name.rfind("env:", 0) == 0) {
        const char* e = std::getenv(name.substr(4).c_str());
        if (!e) {
          d_.error(at, fmt::format("environment variable '{}' is not set", name.substr(4)));
          return YAML::Node("");
        }
        return YAML::Node(std::string(e));
      }
      auto v = lookup(name, at);
      if (!v) {
        d_.error(at, fmt::format("unresolved variable '${{{}}}'", name));
        return YAML::Node("");
      }
      return v;
    };
    if (s.size() > 3 && s.rfind("${", 0) == 0 && s.find('}') == s.size() - 1) {
      auto v = value_of(s.substr(2, s.size() - 3));
      // A var's value is copied at every use: vars of vars of lists grow
      // tenfold a line ("b: [${a}, ${a}, ...]"), as aliases do.
      if (!spend(expanded_size(*v, budget() + 1), file)) return YAML::Node("");
      YAML::Node out = YAML::Clone(*v);
      if (out.IsNull()) out.SetTag(kVarLeftNull);  // the param it fills takes the node's default
      return out;
    }
    std::string result;
    size_t pos = 0;
    while (pos < s.size()) {
      size_t a = s.find("${", pos);
      if (a == std::string::npos) { result += s.substr(pos); break; }
      size_t b = s.find('}', a);
      if (b == std::string::npos) {
        d_.error(at, fmt::format("unterminated '${{' in '{}'", s));
        return n;
      }
      result += s.substr(pos, a - pos);
      auto v = value_of(s.substr(a + 2, b - a - 2));
      result += scalar_text(*v);
      pos = b + 1;
    }
    return YAML::Node(result);
  }

  // What a file receives from the files above it (expand() fills one for
  // its includes: its stack and ambient; expand_include() adds their vars).
  struct Inherited {
    Scope vars;                      // its declared vars, as the include set or passed them
    Origins origins;                 // where those values were written
    // Defaults the includes above give this file and everything it
    // includes (an include's defaults:), over the file's own defaults:.
    TypeDefaults defaults;
    Ambient ambient;                 // every var of the files above, for its own includes
    std::vector<std::string> stack;  // the files above (include cycles)
  };

  // Adds the nodes of `f` under `prefix` to `out`.
  void expand(const ParsedFile& f, const std::string& prefix, const Inherited& from_above, Variant& out,
              const ParamOverrides& overrides, std::set<std::string>& used_overrides) {
    Inherited here;
    here.stack = from_above.stack;
    here.stack.push_back(fs::weakly_canonical(f.path).string());
    Scope scope = resolve_vars(f, from_above.vars);
    Origins origins = from_above.origins;
    if (auto dv = f.root["vars"]; dv && dv.IsMap())
      for (auto kv : dv) origins.emplace(kv.first.as<std::string>(""), loc_of(f.path, kv.second));
    Lookup lookup = [&](const std::string& name, const SourceLoc&) -> std::optional<YAML::Node> {
      auto it = scope.find(name);
      if (it == scope.end()) return std::nullopt;
      return it->second;
    };
    if (prefix.empty())
      for (auto& [k, v] : scope) out.vars[k] = scalar_text(v);
    here.ambient = from_above.ambient;
    for (auto& [k, v] : scope) {
      const auto o = origins.find(k);
      put(here.ambient, k, AmbientVar{v, f.dir, o != origins.end() ? o->second : SourceLoc{}});
    }
    TypeDefaults defaults = read_defaults(f, lookup);
    for (auto& [type, params] : from_above.defaults)
      for (auto& [name, value] : params) put(defaults[type], name, value);
    here.defaults = from_above.defaults;
    // This file's origins while its includes and nodes are read (an
    // include's expand sets its own and puts these back).
    const Origins* const outer_origins = origins_;
    origins_ = &origins;

    // Includes first, so that this file's nodes can connect to them.
    if (auto inc = f.root["include"]) {
      if (!inc.IsMap()) d_.error(loc_of(f.path, inc), "include: must map a prefix to a file or {file, vars, in}");
      else
        for (auto kv : inc) expand_include(f, prefix, kv.first, kv.second, lookup, here, out, overrides, used_overrides);
    }

    if (auto nodes = f.root["nodes"]) {
      if (!nodes.IsMap()) d_.error(loc_of(f.path, nodes), "nodes: must be a mapping of id: {type, params, in}");
      else
        for (auto kv : nodes) read_node(f, prefix, kv.first, kv.second, lookup, defaults, out, overrides, used_overrides);
    }
    if (auto outs = f.root["outputs"]; outs && outs.IsMap())
      for (auto kv : outs)
        if (wants_picture(f, kv.first.as<std::string>(""), kv.second))
          read_picture(f, prefix, kv.first.as<std::string>(""), kv.second, lookup, defaults, out, overrides, used_overrides);
    if (!prefix.empty()) read_interface(f, prefix, lookup, out);
    origins_ = outer_origins;
  }

  // An outputs: entry's picture: (true, false or a mapping of options).
  static bool picture_asked(const YAML::Node& entry) {
    const YAML::Node pic = child(entry, "picture");
    bool on = pic.IsMap();
    if (pic && pic.IsScalar()) YAML::convert<bool>::decode(pic, on);
    return on;
  }
  bool wants_picture(const ParsedFile& f, const std::string& name, const YAML::Node& entry) {
    const YAML::Node pic = child(entry, "picture");
    bool on = false;
    if (pic && !pic.IsMap() && !(pic.IsScalar() && YAML::convert<bool>::decode(pic, on)))
      d_.error(loc_of(f.path, pic), fmt::format("output '{}': picture: is true, false or a mapping of options", name));
    return picture_asked(entry);
  }

  // The nodes an output's picture: makes (picture_chain: for a sequence of
  // meshes, `<name>_mesh` renders each, `<name>_row` lays them out), read as
  // nodes written in the file are (its defaults:, --set <name>_mesh.range=),
  // so that a picture drawn by hand and one asked for have one cache key.
  // Each option goes to the first step that has an input or param of its
  // name; an input given a sequence runs per frame with the value.
  void read_picture(const ParsedFile& f, const std::string& prefix, const std::string& name, const YAML::Node& entry, const Lookup& lookup,
                    const TypeDefaults& defaults, Variant& out, const ParamOverrides& overrides, std::set<std::string>& used_overrides) {
    const YAML::Node from = child(entry, "from"), pic = child(entry, "picture");
    if (!from || !from.IsScalar()) return;  // read_interface or read_outputs says so
    const SourceLoc at = loc_of(f.path, pic);
    const std::string type = type_of(out, parse_ref(subst(from, f.path, lookup).Scalar(), prefix, loc_of(f.path, from)));
    if (type.empty()) return;  // not a port: validation names it
    std::string why;
    const std::vector<PictureStep> chain = picture_chain(type, why);
    if (chain.empty()) return d_.error(at, fmt::format("output '{}': picture: {}", name, why));
    std::vector<YAML::Node> bodies;
    for (const auto& step : chain) {
      YAML::Node body(YAML::NodeType::Map);
      body["type"] = step.type->spec.type();
      body["in"] = YAML::Node(YAML::NodeType::Map);
      body["params"] = YAML::Node(YAML::NodeType::Map);
      body["foreach"] = YAML::Node(YAML::NodeType::Sequence);
      if (step.per_frame) body["foreach"].push_back(step.value_port);
      bodies.push_back(body);
    }
    if (pic.IsMap())
      for (auto option : pic) route_picture_option(f, prefix, name, option, chain, bodies, lookup, out);
    std::string previous;
    for (size_t i = 0; i < chain.size(); ++i) {
      const std::string local = name + "_" + chain[i].type->spec.type().substr(chain[i].type->spec.type().rfind('.') + 1);
      if (i == 0)
        bodies[i]["in"].force_insert(chain[i].value_port, from);
      else
        bodies[i]["in"][chain[i].value_port] = previous + "." + chain[i - 1].out_port;
      if (out.nodes.count(prefix + local))
        return d_.error(at, fmt::format("output '{}': picture: makes node '{}', which the file has already", name, local));
      read_node_named(f, prefix, local, at, bodies[i], lookup, defaults, out, overrides, used_overrides);
      previous = local;
    }
    pictures_[prefix + name] = PortRef{prefix + previous, chain.back().out_port, at};
  }

  // One picture: option, into the first step's body that takes it.
  void route_picture_option(const ParsedFile& f, const std::string& prefix, const std::string& name,
                            const YAML::detail::iterator_value& option, const std::vector<PictureStep>& chain,
                            std::vector<YAML::Node>& bodies, const Lookup& lookup, const Variant& out) {
    const std::string key = option.first.as<std::string>("");
    std::vector<std::string> known;
    for (size_t i = 0; i < chain.size(); ++i) {
      const NodeSpec& spec = chain[i].type->spec;
      if (const PortSpec* in = spec.find_input(key); in && key != chain[i].value_port) {
        bodies[i]["in"].force_insert(option.first, option.second);
        // A sequence into a step that takes one value a frame: with the frames.
        if (chain[i].per_frame && !is_seq_type(in->type) && option.second.IsScalar() &&
            is_seq_type(type_of(out, parse_ref(subst(option.second, f.path, lookup).Scalar(), prefix, loc_of(f.path, option.second)))))
          bodies[i]["foreach"].push_back(key);
        return;
      }
      if (spec.find_param(key)) return bodies[i]["params"].force_insert(option.first, option.second);
      for (const auto& in : spec.inputs())
        if (in.name != chain[i].value_port) known.push_back(in.name);
      for (const auto& p : spec.params()) known.push_back(p.name);
    }
    std::vector<std::string> types;
    for (const auto& step : chain) types.push_back(step.type->spec.type());
    d_.error(loc_of(f.path, option.first),
             fmt::format("output '{}': picture: {} takes no '{}'{}", name, fmt::join(types, " and "), key, did_you_mean(key, known)));
  }

  // The type of what `ref` names ("" where it names no port of a node read
  // so far). An output declared `any` or `seq<any>` (seq.slice, seq.item)
  // has the type of what its one `any` input is given, one level of
  // sequence taken off or put on as the declarations say.
  static std::string type_of(const Variant& out, const PortRef& ref, int depth = 0) {
    if (ref.reported || depth > 64) return "";
    const auto it = out.nodes.find(ref.node);
    if (it == out.nodes.end() || !it->second.type) return "";
    const NodeDef& n = it->second;
    const auto& outs = n.type->spec.outputs();
    const std::string port = ref.port.empty() && outs.size() == 1 ? outs[0].name : ref.port;
    const std::string type = output_type(n, port);
    const PortSpec* declared = n.type->spec.find_output(port);
    if (!declared || declared->type.find("any") == std::string::npos || !n.foreach_ports.empty()) return type;
    const PortSpec* from = nullptr;
    for (const auto& in : n.type->spec.inputs())
      if (in.type.find("any") != std::string::npos && n.inputs.count(in.name)) {
        if (from) return type;  // two: which one it passes on is the node's to say
        from = &in;
      }
    if (!from) return type;
    const std::string given = type_of(out, n.inputs.at(from->name), depth + 1);
    if (given.empty() || given.find("any") != std::string::npos) return type;
    const int levels = int(is_seq_type(declared->type)) - int(is_seq_type(from->type));
    if (levels > 0) return seq_type(given);
    if (levels < 0) return is_seq_type(given) ? seq_elem_type(given) : type;
    return given;
  }

  // One entry of nodes:, typed against its node type's spec.
  void read_node(const ParsedFile& f, const std::string& prefix, const YAML::Node& key, const YAML::Node& body,
                 const Lookup& lookup, const TypeDefaults& defaults, Variant& out, const ParamOverrides& overrides,
                 std::set<std::string>& used_overrides) {
    read_node_named(f, prefix, key.as<std::string>(""), loc_of(f.path, key), body, lookup, defaults, out, overrides, used_overrides);
  }
  void read_node_named(const ParsedFile& f, const std::string& prefix, const std::string& local, const SourceLoc& at,
                       const YAML::Node& body, const Lookup& lookup, const TypeDefaults& defaults, Variant& out,
                       const ParamOverrides& overrides, std::set<std::string>& used_overrides) {
    if (local.empty() || local.find_first_of(". @") != std::string::npos) {
      d_.error(at, fmt::format("node id '{}' must be non-empty without '.', '@' or spaces", local));
      return;
    }
    std::string id = prefix + local;
    if (out.nodes.count(id)) { d_.error(at, fmt::format("node '{}' is defined twice", id)); return; }
    if (includes_.count(id)) { d_.error(at, fmt::format("node '{}' has the name of an include of this file", id)); return; }
    NodeDef nd;
    nd.id = id;
    nd.loc = at;
    if (!body.IsMap()) { d_.error(at, fmt::format("node '{}': expected a mapping with type:", id)); return; }
    check_keys(f.path, body, kNodeKeys, fmt::format("node '{}'", id), d_);
    auto type = body["type"];
    if (!type || !type.IsScalar()) { d_.error(at, fmt::format("node '{}': missing type:", id)); return; }
    nd.type_name = type.Scalar();
    nd.type = Registry::global().find_node(nd.type_name);
    if (!nd.type)
      d_.error(at, fmt::format("node '{}': unknown node type '{}'{}", id, nd.type_name,
                               did_you_mean(nd.type_name, Registry::global().node_type_names())));

    // Params: the type's defaults: entries, the node's own, then --set / sweep overrides.
    std::map<std::string, std::pair<YAML::Node, SourceLoc>> given;
    if (auto d = defaults.find(nd.type_name); d != defaults.end()) given = d->second;
    if (auto ps = body["params"]) {
      if (!ps.IsMap()) d_.error(loc_of(f.path, ps), fmt::format("node '{}': params: must be a mapping", id));
      else
        for (auto p : ps) put(given, p.first.as<std::string>(""), std::pair{subst(p.second, f.path, lookup), value_loc(f, p.first, p.second)});
    }
    if (auto ov = overrides.find(id); ov != overrides.end()) {
      used_overrides.insert(id);
      // The file's own values are checked too, though these replace them:
      // a bad value must not hide behind a sweep and surface when it ends.
      if (nd.type) {
        NodeDef as_written = nd;
        type_params(as_written, given, false);
      }
      for (auto& [pname, pv] : ov->second) put(given, pname, pv);
    }
    if (nd.type) type_params(nd, given);

    if (auto ins = body["in"]) {
      if (!ins.IsMap()) d_.error(loc_of(f.path, ins), fmt::format("node '{}': in: must map port: node.port", id));
      else
        for (auto p : ins) {
          auto port = p.first.as<std::string>("");
          auto ref = subst(p.second, f.path, lookup);
          if (!ref.IsScalar()) { d_.error(loc_of(f.path, p.second), fmt::format("node '{}': input '{}' must be node.port", id, port)); continue; }
          nd.inputs[port] = parse_ref(ref.Scalar(), prefix, loc_of(f.path, p.second));
        }
    }
    if (auto fe = body["foreach"]) {
      auto v = subst(fe, f.path, lookup);
      if (v.IsScalar()) nd.foreach_ports.push_back(v.Scalar());
      else if (v.IsSequence()) for (auto e : v) nd.foreach_ports.push_back(e.as<std::string>(""));
      else d_.error(loc_of(f.path, fe), fmt::format("node '{}': foreach: names an input port (or a list to zip)", id));
      for (auto& p : nd.foreach_ports) nd.param_locs["foreach:" + p] = loc_of(f.path, fe);
    }
    if (auto res = body["resources"]) read_node_resources(f.path, res, subst(res, f.path, lookup), id, nd.resources, d_);
    out.order.push_back(id);
    out.nodes.emplace(id, std::move(nd));
  }

  // Where a param's value was written: its line, or, for a value that is
  // one var ("${size}") given by another file (an include's vars:, a file
  // further up, --set), the line that gave the var its value, so an error in
  // it points where it can be fixed.
  SourceLoc value_loc(const ParsedFile& f, const YAML::Node& key, const YAML::Node& value) const {
    const SourceLoc written = origin_of(f, value);
    return written.file == f.path ? loc_of(f.path, key) : written;
  }
  // Where `value`, written in f, got its text: a whole "${var}" where the
  // var's value was written, anything else where it stands.
  SourceLoc origin_of(const ParsedFile& f, const YAML::Node& value) const {
    if (origins_ && value.IsScalar()) {
      const std::string& s = value.Scalar();
      if (s.size() >= 4 && s.rfind("${", 0) == 0 && s.find('}') == s.size() - 1)
        if (const auto o = origins_->find(s.substr(2, s.size() - 3)); o != origins_->end() && !o->second.file.empty()) return o->second;
    }
    return loc_of(f.path, value);
  }

  // defaults: type -> {param: value}, for every node of that type in this
  // file where the node does not set the param. Not for the files it
  // includes: a learning graph's pictures keep their size when a video
  // graph that includes it renders small (its vars say what it takes).
  TypeDefaults read_defaults(const ParsedFile& f, const Lookup& lookup) { return read_defaults(f, f.root["defaults"], lookup); }
  // A defaults: block written in f (the file's own, or one of its includes').
  TypeDefaults read_defaults(const ParsedFile& f, const YAML::Node& defaults, const Lookup& lookup) {
    TypeDefaults out;
    if (!defaults || defaults.IsNull()) return out;
    if (!defaults.IsMap()) { d_.error(loc_of(f.path, defaults), "defaults: must map a node type to {param: value}"); return out; }
    for (auto kv : defaults) {
      const std::string type = kv.first.as<std::string>("");
      const NodeType* t = Registry::global().find_node(type);
      if (!t) {
        d_.error(loc_of(f.path, kv.first), fmt::format("defaults: unknown node type '{}'{}", type,
                                                       did_you_mean(type, Registry::global().node_type_names())));
        continue;
      }
      if (!kv.second.IsMap()) { d_.error(loc_of(f.path, kv.second), fmt::format("defaults: {}: must map a param to a value", type)); continue; }
      for (auto p : kv.second) {
        const std::string name = p.first.as<std::string>("");
        if (!t->spec.find_param(name)) {
          std::vector<std::string> names;
          for (auto& ps : t->spec.params()) names.push_back(ps.name);
          d_.error(loc_of(f.path, p.first), fmt::format("defaults: {} has no param '{}'{}", type, name, did_you_mean(name, names)));
          continue;
        }
        // Typed here, where it is written, whether or not a node takes it (a
        // bad value is one error at this line; the nodes see only good ones).
        YAML::Node value = subst(p.second, f.path, lookup);
        if (!param_from_yaml(*t->spec.find_param(name), value, loc_of(f.path, p.first), fmt::format("defaults: {}", type), d_)) continue;
        put(out[type], name, std::pair{value, loc_of(f.path, p.first)});
      }
    }
    return out;
  }

  // An included file's outputs: are its interface: the including file
  // connects to `include.name` and never reaches into the file's nodes. An
  // entry names a port (node.port), a node (its ports: include.name.port) or
  // an entry of one of the file's own includes (inner.entry), never a whole
  // include: a reference is at most include.entry.port deep. Every entry
  // must resolve whether or not anything connects to it (out.unconsumed_refs,
  // checked with the edges), but an `optional: true` one, which is absent
  // where its include's file (a var chooses it) lacks the entry.
  void read_interface(const ParsedFile& f, const std::string& prefix, const Lookup& lookup, Variant& out) {
    auto outs = f.root["outputs"];
    if (!outs) return;
    // A file included several times reports a malformed entry once.
    const bool first_time = interface_checked_.insert(f.path).second;
    Diagnostics quiet;
    Diagnostics& d = first_time ? d_ : quiet;
    if (!outs.IsMap()) return d.error(loc_of(f.path, outs), kOutputsShape);
    const std::string include_id = prefix.substr(0, prefix.size() - 1);
    auto& interface = interfaces_[include_id];
    for (auto kv : outs) {
      const std::string name = kv.first.as<std::string>("");
      bool exported = true;  // an include's entries are its interface whatever export: says
      const YAML::Node from = output_from(f, name, kv.second, d, exported);
      if (!from) continue;
      auto ref = entry_ref(f, include_id, name, kv.second, subst(from, f.path, lookup).Scalar(), prefix, loc_of(f.path, from), d);
      if (!ref) continue;
      interface[name] = *ref;
      if (first_time) out.unconsumed_refs.emplace_back(fmt::format("include '{}': output '{}'", include_id, name), interface[name]);
    }
  }

 public:
  // What one outputs: entry of a file included as `include_id` ("" for the
  // top file) names, or nothing where it names no port: an `optional: true`
  // entry whose include lacks it (remembered for the error of whoever
  // connects to it), or one that passes an include through whole, which is
  // an error: a reference through it would reach past that include's
  // interface (`x.learn.data.model`), so each entry its users need is named
  // (`model: learn.model`).
  std::optional<PortRef> entry_ref(const ParsedFile& f, const std::string& include_id, const std::string& name, const YAML::Node& value,
                                   const std::string& text, const std::string& prefix, const SourceLoc& at, Diagnostics& d) {
    if (picture_asked(value)) {  // what read_picture made; nothing where it could not (it said why)
      if (const auto made = pictures_.find(prefix + name); made != pictures_.end()) return made->second;
      return std::nullopt;
    }
    if (is_optional(f, name, value, d)) {
      const std::string first = text.substr(0, text.find('.'));
      const auto inner = interfaces_.find(prefix + first);
      if (!includes_.count(prefix + first)) {
        d.error(at, fmt::format("output '{}': optional: is for an entry of one of this file's includes (one whose file a var "
                                "chooses); '{}' is not an include",
                                name, first));
        return std::nullopt;
      }
      const std::string entry = text.substr(std::min(text.size(), first.size() + 1));
      const std::string entry_name = entry.substr(0, entry.find('.'));
      if (inner == interfaces_.end() || !inner->second.count(entry_name)) {
        absent_[include_id][name] = fmt::format("{} (include '{}') has no output '{}'", include_files_[prefix + first], first, entry_name);
        return std::nullopt;
      }
    }
    PortRef ref = parse_ref(text, prefix, at);
    if (ref.port.empty() && includes_.count(ref.node)) {
      const std::string inner = ref.node.substr(prefix.size());
      std::vector<std::string> names;
      for (auto& [n, _] : interfaces_[ref.node]) names.push_back(n);
      d.error(at, fmt::format("output '{}' passes include '{}' through whole: name each entry its users need, as "
                              "'{}_<entry>: {}.<entry>' (its outputs: {})",
                              name, inner, name, inner, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
      return std::nullopt;
    }
    return ref;
  }

 private:
  // An entry's optional: (true or false; false unless written).
  static bool is_optional(const ParsedFile& f, const std::string& name, const YAML::Node& value, Diagnostics& d) {
    bool optional = false;
    if (auto o = child(value, "optional"); o && !YAML::convert<bool>::decode(o, optional))
      d.error(loc_of(f.path, o), fmt::format("output '{}': optional: is true or false", name));
    return optional;
  }

 public:
  // Interfaces belong to one sweep variant (a var may change them).
  void begin_variant() {
    interfaces_.clear();
    includes_.clear();
    include_files_.clear();
    absent_.clear();
    pictures_.clear();
  }

 private:
  void expand_include(const ParsedFile& f, const std::string& prefix, const YAML::Node& key, const YAML::Node& spec,
                      const Lookup& lookup, const Inherited& here, Variant& out, const ParamOverrides& overrides,
                      std::set<std::string>& used_overrides) {
    std::string name = key.as<std::string>("");
    SourceLoc at = loc_of(f.path, key);
    // Its nodes are named <name>/<id> and its outputs <name>.<output>: a dot
    // or an @ would make those references ambiguous, as in a node id.
    if (name.empty() || name.find_first_of(". @/") != std::string::npos) {
      d_.error(at, fmt::format("include id '{}' must be non-empty without '.', '@', '/' or spaces", name));
      return;
    }
    YAML::Node file_node, vars_node, in_node, defaults_node;
    if (spec.IsScalar()) file_node.reset(spec);
    else if (spec.IsMap()) {
      check_keys(f.path, spec, kIncludeKeys, fmt::format("include '{}'", name), d_);
      file_node.reset(child(spec, "file"));
      vars_node.reset(child(spec, "vars"));
      in_node.reset(child(spec, "in"));
      defaults_node.reset(child(spec, "defaults"));
    }
    if (!file_node || !file_node.IsScalar()) { d_.error(at, fmt::format("include '{}': missing file:", name)); return; }
    if (vars_node && !vars_node.IsNull() && !vars_node.IsMap())
      d_.error(loc_of(f.path, vars_node), fmt::format("include '{}': vars: must map a var of the included file to its value", name));
    if (in_node && !in_node.IsNull() && !in_node.IsMap())
      d_.error(loc_of(f.path, in_node), fmt::format("include '{}': in: must map an included node's input (node.port) to node.port", name));
    std::string rel = subst(file_node, f.path, lookup).Scalar();
    fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : f.dir / rel;
    std::string canon = fs::weakly_canonical(path).string();
    if (std::find(here.stack.begin(), here.stack.end(), canon) != here.stack.end()) {
      d_.error(loc_of(f.path, file_node), fmt::format("include '{}' includes itself ({})", name, rel));
      return;
    }
    const ParsedFile* inc = parse(path.string(), loc_of(f.path, file_node));
    if (!inc) return;
    includes_.insert(prefix + name);
    include_files_[prefix + name] = rel;
    Inherited inner = inherited_by(f, *inc, name, rel, vars_node, lookup, here);
    // The include's defaults: for every node of the file and of what it
    // includes, over what the files above gave (the nearest include wins, as
    // for vars).
    for (auto& [type, params] : read_defaults(f, defaults_node, lookup))
      for (auto& [pname, value] : params) put(inner.defaults[type], pname, value);
    std::string inner_prefix = prefix + name + "/";
    size_t before = out.order.size();
    expand(*inc, inner_prefix, inner, out, overrides, used_overrides);
    if (in_node && in_node.IsMap()) wire_inputs(f, prefix, name, in_node, before, lookup, out);
  }

  // What an included file receives: the vars its include sets (each must be
  // one it declares), and those it declares that the files above have.
  Inherited inherited_by(const ParsedFile& f, const ParsedFile& inc, const std::string& name, const std::string& rel,
                         const YAML::Node& vars_node, const Lookup& lookup, const Inherited& here) {
    Inherited inner;
    inner.stack = here.stack;
    inner.ambient = here.ambient;
    inner.defaults = here.defaults;
    std::set<std::string> declared;
    if (auto dv = inc.root["vars"]; dv && dv.IsMap())
      for (auto kv : dv) declared.insert(kv.first.as<std::string>(""));
    const std::set<std::string> paths = path_vars(inc);
    if (vars_node && vars_node.IsMap()) {
      for (auto kv : vars_node) {
        auto vn = kv.first.as<std::string>("");
        if (!declared.count(vn))
          d_.error(loc_of(f.path, kv.first), fmt::format("include '{}': {} declares no var '{}'{}", name, rel, vn,
                                                          did_you_mean(vn, {declared.begin(), declared.end()})));
        YAML::Node value = subst(kv.second, f.path, lookup);
        put(inner.vars, vn, paths.count(vn) ? anchored(value, f.dir) : value);  // written in the including file
        put(inner.origins, vn, origin_of(f, kv.second));
      }
    }
    // A var the included file declares and the include does not set takes
    // the value of the same name from the files above, when one has it: a
    // graph states `seconds: 36` once, and every file it includes (and
    // they include) computes with it, whether or not the files between
    // declare it.
    for (const auto& vn : declared)
      if (!inner.vars.count(vn))
        if (auto a = here.ambient.find(vn); a != here.ambient.end()) {
          put(inner.vars, vn, paths.count(vn) ? anchored(a->second.value, a->second.dir) : a->second.value);
          put(inner.origins, vn, a->second.written);
        }
    return inner;
  }

  // The includer's connections into the included nodes' open inputs (the
  // include's in:), the nodes added since `before`.
  void wire_inputs(const ParsedFile& f, const std::string& prefix, const std::string& name, const YAML::Node& in_node, size_t before,
                   const Lookup& lookup, Variant& out) {
    const std::string inner_prefix = prefix + name + "/";
    for (auto kv : in_node) {
      std::string target = kv.first.as<std::string>("");
      auto dot = target.rfind('.');
      SourceLoc tl = loc_of(f.path, kv.first);
      std::string inner_id = inner_prefix + target.substr(0, dot == std::string::npos ? 0 : dot);
      auto it = out.nodes.find(inner_id);
      if (dot == std::string::npos || it == out.nodes.end()) {
        std::vector<std::string> cands;
        for (size_t i = before; i < out.order.size(); ++i) cands.push_back(out.order[i].substr(inner_prefix.size()));
        d_.error(tl, fmt::format("include '{}': in: '{}' must name an included node's input as node.port{}", name,
                                 target, did_you_mean(target.substr(0, dot), cands)));
        continue;
      }
      auto ref = subst(kv.second, f.path, lookup);
      it->second.inputs[target.substr(dot + 1)] = parse_ref(ref.Scalar(), prefix, loc_of(f.path, kv.second));
    }
  }

 public:
  // `node.port`, `node` (its only output), or a path through include
  // interfaces: `include.entry[.entry...][.port]` (see read_interface). A
  // reference to an include itself (no entry left) stays as it is, for the
  // error that names its outputs.
  PortRef parse_ref(const std::string& s, const std::string& prefix, const SourceLoc& at) {
    std::vector<std::string> parts;
    for (size_t start = 0;;) {
      const size_t dot = s.find('.', start);
      parts.push_back(s.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    PortRef r{prefix + parts[0], "", at};
    auto broken = [&](std::string message) {
      d_.error(at, std::move(message));
      r.reported = true;
      return r;
    };
    // An included node is reached through its include's interface
    // (include.output), never by its id: the interface is what the included
    // file promises to keep.
    if (const auto slash = parts[0].find('/'); slash != std::string::npos) {
      const std::string include = parts[0].substr(0, slash);
      std::vector<std::string> names;
      if (auto it = interfaces_.find(prefix + include); it != interfaces_.end())
        for (auto& [n, _] : it->second) names.push_back(n);
      return broken(fmt::format("'{}' reaches into include '{}' past its interface: connect to {}.<output> (its outputs: {})", s,
                                include, include, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
    }
    for (size_t i = 1; i < parts.size(); ++i) {
      auto it = interfaces_.find(r.node);
      if (it == interfaces_.end()) {
        if (includes_.count(r.node))
          return broken(fmt::format("include '{}' declares no outputs: to connect to (in '{}')", r.node, s));
        if (i + 1 != parts.size() || !r.port.empty())
          return broken(fmt::format("'{}': '{}' is a node, and a node's port ends a reference", s, r.node));
        r.port = parts[i];
        return r;
      }
      auto entry = it->second.find(parts[i]);
      if (entry == it->second.end()) {
        std::vector<std::string> names;
        for (auto& [n, _] : it->second) names.push_back(n);
        const auto absent = absent_.find(r.node);
        if (absent != absent_.end() && absent->second.count(parts[i]))
          return broken(fmt::format("'{}': output '{}' of include '{}' is optional, and absent here: {}", s, parts[i], r.node,
                                    absent->second.at(parts[i])));
        return broken(fmt::format("include '{}' has no output '{}'{} (its outputs: {})", r.node, parts[i],
                                  did_you_mean(parts[i], names), fmt::join(names, ", ")));
      }
      r.node = entry->second.node;
      r.port = entry->second.port;
      if (!r.port.empty() && i + 1 != parts.size())
        return broken(fmt::format("'{}': '{}' of include '{}' is a port, and a port ends a reference", s, parts[i], it->first));
    }
    return r;
  }

  // `given` typed into nd.params; with `complete` false only what is given
  // is checked (a value an override replaces), no param is missing.
  void type_params(NodeDef& nd, const std::map<std::string, std::pair<YAML::Node, SourceLoc>>& given, bool complete = true) {
    const NodeSpec& spec = nd.type->spec;
    std::vector<std::string> names;
    for (auto& p : spec.params()) names.push_back(p.name);
    for (auto& [name, v] : given) {
      if (!spec.find_param(name))
        d_.error(v.second, fmt::format("node '{}' ({}): unknown param '{}'{}", nd.id, spec.type(), name, did_you_mean(name, names)));
    }
    for (auto& p : spec.params()) {
      auto it = given.find(p.name);
      // A var left null (`vae_epochs: ~`, used as "${vae_epochs}") gives the
      // param its default: a graph's knob can pass a node's default through
      // without writing it a second time. A null written in the node itself
      // (`size:`) is still an error: a value left out by mistake.
      if (it != given.end() && it->second.first.IsNull() && it->second.first.Tag() == kVarLeftNull && p.default_value) it = given.end();
      if (it == given.end()) {
        if (!complete) continue;
        if (p.default_value) nd.params.set(p.name, *p.default_value);
        else d_.error(nd.loc, fmt::format("node '{}' ({}): required param '{}' is not set", nd.id, spec.type(), p.name));
        continue;
      }
      nd.param_locs[p.name] = it->second.second;
      auto value = param_from_yaml(p, it->second.first, it->second.second, fmt::format("node '{}'", nd.id), d_);
      if (value) nd.params.set(p.name, *value);
    }
  }

  Key file_hash() const { return file_hash_.digest(); }

 private:
  size_t budget() const { return kSubstitutedNodesFloor + bytes_read_; }
  // Counts `n` nodes made by substitution; false (with one error) once the
  // graph has made more than budget().
  bool spend(size_t n, const std::string& file) {
    made_ += n;
    if (made_ <= budget()) return true;
    if (!over_budget_)
      d_.error({file, 1, 1}, fmt::format("substituting vars makes more than {} YAML nodes (vars of vars of lists?); "
                                         "a graph needs far fewer", budget()));
    over_budget_ = true;
    return false;
  }
  size_t made_ = 0, bytes_read_ = 0;
  bool over_budget_ = false;

  Diagnostics& d_;
  std::map<std::string, ParsedFile> files_;
  std::map<std::string, std::map<std::string, PortRef>> interfaces_;  // include id -> its outputs: entries
  std::set<std::string> includes_;                                    // include ids (no node takes one)
  std::map<std::string, std::string> include_files_;                  // include id -> its file, as written
  std::map<std::string, std::map<std::string, std::string>> absent_;  // include id -> optional entry it lacks -> why
  std::map<std::string, PortRef> pictures_;                           // prefix + output name -> what its picture: made
  std::set<fs::path> interface_checked_;                              // files whose outputs: were checked
  const Origins* origins_ = nullptr;                                  // the vars' origins of the file whose nodes are read
  Hasher file_hash_;
};

void read_outputs(const ParsedFile& f, Loader& loader, Variant& out, Diagnostics& d) {
  auto outs = f.root["outputs"];
  if (!outs) return;
  if (!outs.IsMap()) { d.error(loc_of(f.path, outs), kOutputsShape); return; }
  Loader::Lookup lookup = [&](const std::string& name, const SourceLoc&) -> std::optional<YAML::Node> {
    auto it = out.vars.find(name);
    if (it == out.vars.end()) return std::nullopt;
    return YAML::Node(it->second);
  };
  for (auto kv : outs) {
    OutputDef o;
    o.name = kv.first.as<std::string>("");
    o.loc = loc_of(f.path, kv.first);
    bool exported = true;  // export: false: an entry of the file's interface only (see read_interface)
    const YAML::Node from = output_from(f, o.name, kv.second, d, exported);
    if (kv.second.IsMap()) {
      if (auto fl = kv.second["file"]) o.file = loader.subst(fl, f.path, lookup).Scalar();
      if (auto mp = kv.second["metrics_prefix"]) o.metrics_prefix = loader.subst(mp, f.path, lookup).Scalar();
    }
    if (!from) continue;
    auto ref = loader.entry_ref(f, "", o.name, kv.second, loader.subst(from, f.path, lookup).Scalar(), "", loc_of(f.path, from), d);
    if (!ref) continue;
    o.from = *ref;
    if (!exported) {
      out.unconsumed_refs.emplace_back(fmt::format("output '{}'", o.name), o.from);
      continue;
    }
    if (o.file.empty()) o.file = o.name;
    if (o.file.find("..") != std::string::npos || fs::path(o.file).is_absolute())
      d.error(o.loc, fmt::format("output '{}': file '{}' must stay inside the run folder", o.name, o.file));
    out.outputs.push_back(o);
  }
}

}  // namespace

std::string output_type(const NodeDef& n, const std::string& port) {
  if (!n.type) return "";
  auto* p = n.type->spec.find_output(port);
  if (!p) return "";
  return n.foreach_ports.empty() ? p->type : seq_type(p->type);
}

namespace {

// --set name=value: a var if there is no dot, else node.param.
std::vector<Assignment> parse_sets(const std::vector<std::string>& given, Diagnostics& d) {
  std::vector<Assignment> sets;
  for (auto& s : given) {
    auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      d.error({"--set " + s, 0, 0}, "--set expects name=value or node.param=value");
      continue;
    }
    YAML::Node v;
    try {
      v = YAML::Load(s.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      d.error({"--set " + s, 0, 0}, "value is not valid YAML: " + e.msg);
      continue;
    }
    if (expands_past(v, kMaxExpandedNodes)) {
      d.error({"--set " + s.substr(0, eq), 0, 0}, fmt::format("the value expands to more than {} YAML nodes", kMaxExpandedNodes));
      continue;
    }
    if (v.IsNull()) v = YAML::Node(std::string());
    sets.push_back({s.substr(0, eq), v, SourceLoc{"--set " + s, 0, 0}});
  }
  return sets;
}

// One sweep variant: its assignments and the --sets (vars, or node params
// by the node's id) applied, the files expanded, outputs read, validated.
Variant load_variant(Loader& loader, const ParsedFile& top, const std::string& file, const std::vector<Assignment>& sweep,
                     const std::vector<Assignment>& sets, const std::set<std::string>& declared_vars, Diagnostics& d) {
  Variant v;
  Scope var_over;
  Origins var_origins;
  ParamOverrides param_over;
  std::vector<std::string> labels;
  auto apply = [&](const Assignment& a) {
    auto dot = a.name.rfind('.');
    if (dot == std::string::npos) {
      if (!declared_vars.count(a.name))
        d.error(a.loc, fmt::format("no var '{}' in {}{}", a.name, file, did_you_mean(a.name, {declared_vars.begin(), declared_vars.end()})));
      put(var_over, a.name, a.value);
      put(var_origins, a.name, a.loc);
    } else {
      put(param_over[a.name.substr(0, dot)], a.name.substr(dot + 1), std::pair{a.value, a.loc});
    }
  };
  for (auto& a : sweep) {
    apply(a);
    v.assignments.emplace_back(a.name, scalar_text(a.value));
    labels.push_back(a.name + "=" + scalar_text(a.value));
  }
  for (auto& a : sets) apply(a);
  for (size_t i = 0; i < labels.size(); ++i) v.label += (i ? "," : "") + labels[i];
  std::set<std::string> used;
  loader.begin_variant();
  Loader::Inherited top_level;
  top_level.vars = var_over;
  top_level.origins = var_origins;
  loader.expand(top, "", top_level, v, param_over, used);
  for (auto& [node, by_param] : param_over)
    if (!used.count(node)) {
      std::vector<std::string> ids(v.order.begin(), v.order.end());
      d.error(by_param.begin()->second.second, fmt::format("no node '{}' to set a param on{}", node, did_you_mean(node, ids)));
    }
  read_outputs(top, loader, v, d);
  validate_variant(v, d);
  return v;
}

}  // namespace

GraphDef load_graph(const std::string& file, const LoadOptions& opts) {
  Diagnostics d;
  Loader loader(d);
  GraphDef g;
  g.file = file;
  g.abs_file = fs::absolute(file).lexically_normal().string();
  const ParsedFile* top = loader.parse(file, {});
  if (!top) throw GraphError(d);
  std::vector<Assignment> sets = parse_sets(opts.sets, d);
  std::set<std::string> declared_vars;
  if (auto dv = top->root["vars"]; dv && dv.IsMap())
    for (auto kv : dv) declared_vars.insert(kv.first.as<std::string>(""));
  // A path var set on the command line is relative to where furrow runs.
  const std::set<std::string> top_paths = Loader::path_vars(*top);
  for (auto& a : sets)
    if (top_paths.count(a.name)) a.value = Loader::anchored(a.value, fs::current_path());
  for (auto& sweep : expand_sweep(top->root, top->path, d)) g.variants.push_back(load_variant(loader, *top, file, sweep, sets, declared_vars, d));
  g.file_hash = loader.file_hash().hex();

  // The same mistake shows once, not once per sweep variant.
  Diagnostics unique;
  std::set<std::string> seen;
  for (auto& item : d.items())
    if (seen.insert(item.loc.str() + item.message).second) unique.error(item.loc, item.message);
  if (!unique.ok()) throw GraphError(unique);
  return g;
}

}  // namespace furrow
