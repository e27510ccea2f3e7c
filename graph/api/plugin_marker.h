#pragma once
// The mark a Furrow plugin carries in its file, read without loading it:
// dlopen runs a library's constructors, so a library must be known to be a
// plugin of this engine's ABI before it is opened.
//
// FURROW_PLUGIN puts the text "furrow-plugin abi=<N>" in an ELF section
// named .furrow_plugin; read_plugin_marker finds that section through the
// section headers and gives N back, or says why there is none.
//
//   PluginMarker m = read_plugin_marker("build/lib/furrow/plugins/mapops.so");
//   if (!m.abi) throw std::runtime_error(m.problem);  // "not an ELF file", ...
#include <filesystem>
#include <optional>
#include <string>

namespace furrow {

inline constexpr const char* kPluginMarkerSection = ".furrow_plugin";
inline constexpr const char* kPluginMarkerPrefix = "furrow-plugin abi=";

struct PluginMarker {
  std::optional<int> abi;  // set when the file carries the mark
  std::string problem;     // otherwise why not, in a few words
};

// Reads only the ELF header, the section headers, their names and the
// marker section; every offset and size is checked against the file.
PluginMarker read_plugin_marker(const std::filesystem::path& file);

}  // namespace furrow
