#include "graph/api/plugin_marker.h"

#include <elf.h>

#include <cstring>
#include <fstream>
#include <vector>

namespace furrow {

namespace {

// Reads `n` bytes at `offset`, or nothing when they are not all there.
bool read_at(std::ifstream& in, uint64_t file_size, uint64_t offset, uint64_t n, void* out) {
  if (offset > file_size || n > file_size - offset) return false;
  in.seekg(std::streamoff(offset));
  return bool(in.read(static_cast<char*>(out), std::streamsize(n)));
}

PluginMarker problem(std::string why) { return PluginMarker{std::nullopt, std::move(why)}; }

}  // namespace

PluginMarker read_plugin_marker(const std::filesystem::path& file) {
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) return problem("cannot read it: " + ec.message());
  std::ifstream in(file, std::ios::binary);
  if (!in) return problem("cannot open it");
  Elf64_Ehdr eh;
  if (!read_at(in, size, 0, sizeof eh, &eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) return problem("not an ELF file");
  // Furrow runs on 64-bit little-endian hosts; another class or byte order
  // could not be loaded into this process anyway.
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB) return problem("not a 64-bit little-endian ELF file");
  if (eh.e_type != ET_DYN) return problem("not a shared library");
  if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 || eh.e_shnum > 4096 || eh.e_shstrndx >= eh.e_shnum)
    return problem("no section headers to find the plugin mark in");
  std::vector<Elf64_Shdr> sections(eh.e_shnum);
  if (!read_at(in, size, eh.e_shoff, uint64_t(eh.e_shnum) * sizeof(Elf64_Shdr), sections.data()))
    return problem("its section headers lie past its end");
  const Elf64_Shdr& names = sections[eh.e_shstrndx];
  if (names.sh_size > (1u << 24)) return problem("its section names are too large");
  std::string name_table(names.sh_size, '\0');
  if (!read_at(in, size, names.sh_offset, names.sh_size, name_table.data())) return problem("its section names lie past its end");
  for (const Elf64_Shdr& s : sections) {
    if (s.sh_name >= name_table.size()) continue;
    const char* name = name_table.c_str() + s.sh_name;  // the table ends in a NUL (checked by strnlen below)
    if (::strnlen(name, name_table.size() - s.sh_name) == name_table.size() - s.sh_name || std::strcmp(name, kPluginMarkerSection) != 0)
      continue;
    if (s.sh_type == SHT_NOBITS || s.sh_size > 256) return problem("its plugin mark is malformed");
    std::string text(s.sh_size, '\0');
    if (!read_at(in, size, s.sh_offset, s.sh_size, text.data())) return problem("its plugin mark lies past its end");
    text = text.c_str();  // up to the first NUL
    const std::string prefix = kPluginMarkerPrefix;
    if (text.rfind(prefix, 0) != 0) return problem("its plugin mark is malformed");
    const std::string digits = text.substr(prefix.size());
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos)
      return problem("its plugin mark is malformed");
    return PluginMarker{std::stoi(digits), ""};
  }
  return problem("it has no Furrow plugin mark (a .furrow_plugin section)");
}

}  // namespace furrow
