#pragma once
// The fuzzers' bytes as a file: Furrow's loaders read paths, so each input
// is written to one file per process (under $TMPDIR or /tmp) and read back
// from there. Loaders may reject it with any std::exception; a crash, a
// sanitizer report or a hang is what the fuzzer is after.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace furrow::fuzz {

// A folder of this process's own, made once.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const char* t = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") / ("furrow-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `data` to scratch()/name and returns that path.
inline std::filesystem::path as_file(const uint8_t* data, size_t size, const std::string& name) {
  const std::filesystem::path p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return p;
}

}  // namespace furrow::fuzz
