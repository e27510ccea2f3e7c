#pragma once
// Plugins: shared libraries of node (and value) types loaded at run time.
//
// A plugin is a MODULE library (CMake: furrow_add_plugin) whose sources use
// FURROW_NODE / FURROW_VALUE_TYPE as built-in nodes do, plus once:
//
//   FURROW_PLUGIN("mapops", "Float-map operations: blur, resize, statistics")
//
// The engine reads the ABI version the plugin was built against from the
// file (plugin_marker.h) and refuses a mismatch, or a library that is not a
// plugin, before loading it: no code of a refused library runs.
#include <filesystem>
#include <string>
#include <vector>

#include "graph/api/registry.h"

// Bump whenever a change to the engine's headers breaks plugins built before it.
#define FURROW_ENGINE_ABI 3  // 2: Node::infer; 3: ComputeContext::append_frame with frame times

namespace furrow {

struct PluginInfo {
  std::string name, doc;
  std::filesystem::path file;
};

// Loads one plugin file; throws std::runtime_error with a clear reason
// (not a plugin, another ABI, missing dependency, duplicate node types).
// `origin`: what its node types say they come from (default: the file).
PluginInfo load_plugin(const std::filesystem::path& file, const std::string& origin = "");

// Loads every plugin in: the default folder next to the furrow binary
// (../lib/furrow/plugins), each entry of FURROW_PLUGIN_PATH (files or
// folders, ':'-separated), then each explicit path. Already loaded files are skipped.
std::vector<PluginInfo> load_plugins(const std::vector<std::string>& explicit_paths, bool include_default = true);

}  // namespace furrow

#define FURROW_PLUGIN_STR2(x) #x
#define FURROW_PLUGIN_STR(x) FURROW_PLUGIN_STR2(x)
#define FURROW_PLUGIN(name, doc)                                                                   \
  extern "C" __attribute__((section(".furrow_plugin"), used, visibility("default")))               \
  const char furrow_plugin_marker[] = "furrow-plugin abi=" FURROW_PLUGIN_STR(FURROW_ENGINE_ABI);   \
  extern "C" __attribute__((visibility("default"))) int furrow_plugin_abi() { return FURROW_ENGINE_ABI; } \
  extern "C" __attribute__((visibility("default"))) const char* furrow_plugin_name() { return name; }     \
  extern "C" __attribute__((visibility("default"))) const char* furrow_plugin_doc() { return doc; }       \
  extern "C" __attribute__((visibility("default"))) void furrow_plugin_register(::furrow::Registry* r) {  \
    ::furrow::register_this_module(*r);                                                            \
  }
