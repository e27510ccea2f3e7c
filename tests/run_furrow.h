#pragma once
// The furrow command as a user runs it, for the tests that drive the CLI:
// `sh("run g.yaml --out O", dir)` runs it in `dir` and gives the exit code
// and everything it printed; read_json reads what it wrote.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.h"

namespace furrow::test {

struct Result {
  int code;
  std::string out;
};

inline Result sh(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path log = dir / "cmd.log";
  const std::string cmd = "cd '" + dir.string() + "' && " + std::string(FURROW_BIN) + " " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, read_text(log)};
}

// The engine's tour (graphs/examples/tour.yaml and its include) into `to`.
inline void copy_tour(const std::filesystem::path& to) {
  const std::filesystem::path src = std::filesystem::path(FURROW_SOURCE_DIR) / "graphs" / "examples";
  std::filesystem::create_directories(to / "lib");
  std::filesystem::copy_file(src / "tour.yaml", to / "tour.yaml");
  std::filesystem::copy_file(src / "lib" / "animated_noise.yaml", to / "lib" / "animated_noise.yaml");
}

inline nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(read_text(p)); }

}  // namespace furrow::test
