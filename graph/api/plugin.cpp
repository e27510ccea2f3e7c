#include "graph/api/plugin.h"

#include <cstdlib>
#include <dlfcn.h>
#include <fmt/format.h>
#include <mutex>
#include <set>
#include <sstream>
#include <unistd.h>

#include "base/io/this_process.h"
#include "graph/api/plugin_marker.h"

namespace fs = std::filesystem;

namespace furrow {

namespace {
std::mutex g_mu;
std::vector<PluginInfo> g_loaded;
std::set<std::string> g_files;

fs::path self_exe_dir() { return this_executable().parent_path(); }
}  // namespace


PluginInfo load_plugin(const fs::path& file, const std::string& origin) {
  std::lock_guard<std::mutex> lk(g_mu);
  std::error_code ec;
  fs::path canon = fs::weakly_canonical(file, ec);
  if (!fs::is_regular_file(canon)) throw std::runtime_error(fmt::format("plugin '{}': no such file", file.string()));
  for (auto& p : g_loaded)
    if (p.file == canon) return p;
  // Checked in the file first: dlopen would run the library's constructors.
  const PluginMarker mark = read_plugin_marker(canon);
  if (!mark.abi) throw std::runtime_error(fmt::format("'{}' is not a Furrow plugin: {}", file.string(), mark.problem));
  if (*mark.abi != FURROW_ENGINE_ABI)
    throw std::runtime_error(fmt::format("plugin '{}' was built for engine ABI {}, this furrow has ABI {}: rebuild the plugin",
                                         file.string(), *mark.abi, FURROW_ENGINE_ABI));
  void* h = ::dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw std::runtime_error(fmt::format("plugin '{}' could not be loaded: {}", file.string(), ::dlerror()));
  using AbiFn = int (*)();
  using NameFn = const char* (*)();
  using RegFn = void (*)(Registry*);
  auto abi = reinterpret_cast<AbiFn>(::dlsym(h, "furrow_plugin_abi"));
  auto name = reinterpret_cast<NameFn>(::dlsym(h, "furrow_plugin_name"));
  auto doc = reinterpret_cast<NameFn>(::dlsym(h, "furrow_plugin_doc"));
  auto reg = reinterpret_cast<RegFn>(::dlsym(h, "furrow_plugin_register"));
  if (!abi || !name || !reg) {
    ::dlclose(h);
    throw std::runtime_error(fmt::format("'{}' is not a Furrow plugin (it has no FURROW_PLUGIN entry points)", file.string()));
  }
  if (abi() != FURROW_ENGINE_ABI) {
    int got = abi();
    ::dlclose(h);
    throw std::runtime_error(fmt::format("plugin '{}' was built for engine ABI {}, this furrow has ABI {}: rebuild the plugin",
                                         file.string(), got, FURROW_ENGINE_ABI));
  }
  try {
    Registry::global().set_loading_origin(origin.empty() ? canon.string() : origin);
    reg(&Registry::global());
    Registry::global().set_loading_origin("");
  } catch (const std::exception& e) {
    Registry::global().set_loading_origin("");
    throw std::runtime_error(fmt::format("plugin '{}': {}", file.string(), e.what()));
  }
  // The handle stays open for the life of the process: node code lives in it.
  PluginInfo info{name(), doc ? doc() : "", canon};
  g_loaded.push_back(info);
  return info;
}

std::vector<PluginInfo> load_plugins(const std::vector<std::string>& explicit_paths, bool include_default) {
  std::vector<fs::path> candidates;
  auto add_entry = [&](const fs::path& p, bool must_exist) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> files;
      for (auto& e : fs::directory_iterator(p, ec))
        if (e.path().extension() == ".so") files.push_back(e.path());
      std::sort(files.begin(), files.end());
      candidates.insert(candidates.end(), files.begin(), files.end());
    } else if (must_exist || fs::exists(p, ec)) {
      candidates.push_back(p);
    }
  };
  if (include_default) {
    auto dir = self_exe_dir();
    if (!dir.empty()) add_entry(dir / ".." / "lib" / "furrow" / "plugins", false);
  }
  if (const char* env = std::getenv("FURROW_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) add_entry(item, true);
  }
  for (auto& p : explicit_paths) add_entry(p, true);
  std::vector<PluginInfo> out;
  for (auto& c : candidates) out.push_back(load_plugin(c));
  return out;
}

}  // namespace furrow
