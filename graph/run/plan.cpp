#include "graph/run/plan.h"

#include <fmt/format.h>

#include <filesystem>

#include "graph/load/diagnostics.h"
#include "graph/api/registry.h"

namespace fs = std::filesystem;

namespace furrow {

Key frame_key(const Key& node_key, size_t frame) {
  Hasher h;
  h.add("furrow.frame/1").add(node_key).add(uint64_t(frame));
  return h.digest();
}

Key output_key(const Key& key, const std::string& port) {
  Hasher h;
  h.add("furrow.output/1").add(key).add(port);
  return h.digest();
}

namespace {

// A folder param names a data set (ICT-FaceKit's is 127 MB in 60 files), not
// a system folder: hashing /usr/lib's content took over a minute before the
// first node ran. Past these the param is an error that says so.
constexpr size_t kMaxFolderFiles = 20000;
constexpr uint64_t kMaxFolderBytes = uint64_t(4) << 30;

// Kernel and device files are not data: their reads never end (/dev/zero),
// change between reads (/proc) or block.
bool is_system_path(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  const std::string s = (ec ? p : c).string();
  for (const char* root : {"/proc/", "/sys/", "/dev/"})
    if (s.rfind(root, 0) == 0) return true;
  return false;
}

// A param naming an input file or folder contributes its content, not its
// location, so that two checkouts share cache entries. Throws what is wrong
// with the path (the caller adds where the param is set).
void hash_input_path(Hasher& h, const std::string& p) {
  std::error_code ec;
  if (is_system_path(p)) throw std::runtime_error(fmt::format("'{}' is a system file, not data", p));
  const fs::file_status st = fs::status(p, ec);
  if (fs::is_regular_file(st)) {
    h.add("file").add(fs::path(p).filename().string()).add_file_content(p);
  } else if (fs::is_directory(st)) {
    std::vector<fs::path> files;
    uint64_t bytes = 0;
    fs::recursive_directory_iterator it(p, ec), end;
    for (; !ec && it != end; it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      files.push_back(it->path());
      bytes += it->file_size(ec);
      if (files.size() > kMaxFolderFiles || bytes > kMaxFolderBytes)
        throw std::runtime_error(fmt::format("the folder '{}' holds over {} files or {}: name the data's own folder", p,
                                             kMaxFolderFiles, "4 GiB"));
    }
    if (ec) throw std::runtime_error(fmt::format("cannot list the folder '{}': {}", p, ec.message()));
    std::sort(files.begin(), files.end());
    h.add("dir").add(uint64_t(files.size()));
    for (auto& f : files) h.add(fs::relative(f, p).string()).add_file_content(f);
  } else if (fs::exists(st)) {
    throw std::runtime_error(fmt::format("'{}' is neither a file nor a folder", p));
  } else {
    h.add("missing").add(p);  // the node reports it, or it is an output to be made
  }
}

Key node_key(const std::string& id, const NodeDef& n, const std::map<std::string, Key>& input_keys) {
  Hasher h;
  const NodeSpec& spec = n.type->spec;
  h.add("furrow.node/1").add(spec.type()).add(spec.version());
  h.add(uint64_t(n.foreach_ports.size()));
  for (auto& p : n.foreach_ports) h.add(p);
  for (auto& p : spec.params()) {
    const ParamValue& v = n.params.get(p.name);
    if (!p.keyed_at_default && p.default_value && v == *p.default_value) continue;
    h.add(p.name);
    if (p.kind == ParamKind::Path && p.input_file && !std::get<std::string>(v).empty()) {
      try {
        hash_input_path(h, std::get<std::string>(v));
      } catch (const std::exception& e) {
        Diagnostics d;
        d.error(n.param_locs.count(p.name) ? n.param_locs.at(p.name) : n.loc, fmt::format("node '{}' param '{}': {}", id, p.name, e.what()));
        throw GraphError(std::move(d));
      }
    } else
      hash_param_value(h, v);
  }
  h.add("extra");
  n.type->make()->hash(n.params, h);  // the node's own account of what else it depends on
  h.add("inputs").add(uint64_t(input_keys.size()));
  for (auto& [port, k] : input_keys) h.add(port).add(k);
  return h.digest();
}

}  // namespace

Plan make_plan(const GraphDef& g) {
  Plan plan;
  plan.graph = &g;
  std::map<Key, size_t> by_key;
  std::vector<std::map<std::string, size_t>> variant_index(g.variants.size());  // graph id -> plan index

  for (size_t vi = 0; vi < g.variants.size(); ++vi) {
    const Variant& v = g.variants[vi];
    auto& index = variant_index[vi];
    // Adds node `id`, its inputs all planned already.
    auto add = [&](const std::string& id) {
      const NodeDef& n = v.nodes.at(id);
      std::map<std::string, Key> in_keys;
      std::map<std::string, PlanInput> inputs;
      for (auto& [port, ref] : n.inputs) {
        const size_t up = index.at(ref.node);
        in_keys[port] = plan.nodes[up].out_keys.at(ref.port);
        inputs[port] = PlanInput{up, ref.port, ref.str()};
      }
      Key k = node_key(id, n, in_keys);
      size_t idx;
      if (auto it = by_key.find(k); it != by_key.end()) {
        idx = it->second;
      } else {
        PlanNode pn;
        pn.graph_id = id;
        pn.def = &n;
        pn.key = k;
        for (auto& o : n.type->spec.outputs()) pn.out_keys[o.name] = output_key(k, o.name);
        pn.inputs = inputs;
        for (auto& [_, in] : inputs)
          if (std::find(pn.deps.begin(), pn.deps.end(), in.node) == pn.deps.end()) pn.deps.push_back(in.node);
        Hasher r;
        r.add(g.abs_file).add(id).add(v.label);
        pn.recipe_id = r.digest().hex();
        idx = plan.nodes.size();
        plan.nodes.push_back(std::move(pn));
        by_key[k] = idx;
      }
      plan.nodes[idx].variants.push_back(v.label);
      index[id] = idx;
    };
    for (auto& id : upstream_first(v)) add(id);  // validate_variant has ruled out cycles
    for (auto& o : v.outputs) {
      PlanOutput po;
      po.def = &o;
      po.variant = v.label;
      po.node = index.at(o.from.node);
      po.port = o.from.port;
      plan.outputs.push_back(po);
    }
  }

  // Display ids: the plain graph id where one plan node carries it, else id@variant.
  std::map<std::string, int> uses;
  for (auto& n : plan.nodes) uses[n.graph_id]++;
  for (auto& n : plan.nodes) {
    n.id = n.graph_id;
    if (uses[n.graph_id] > 1) n.id += "@" + fmt::format("{}", fmt::join(n.variants, "|"));
  }
  return plan;
}

}  // namespace furrow
