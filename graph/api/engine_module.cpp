// Registers the engine's own value types and the library versions that go
// into every run record.
#include <Eigen/Core>
#include <fmt/format.h>
#include <oneapi/tbb/version.h>
#include <xxhash.h>

#include <nlohmann/json.hpp>

#include "graph/api/registry.h"

namespace furrow {

static std::string compiler() {
#if defined(__clang__)
  return fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  return fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  return "unknown";
#endif
}

FURROW_LIBRARY_VERSION("oneTBB", TBB_VERSION_STRING);
FURROW_LIBRARY_VERSION("Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION));
FURROW_LIBRARY_VERSION("fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100));
FURROW_LIBRARY_VERSION("nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH));
FURROW_LIBRARY_VERSION("xxHash", fmt::format("{}.{}.{}", XXH_VERSION_MAJOR, XXH_VERSION_MINOR, XXH_VERSION_RELEASE));
FURROW_LIBRARY_VERSION("compiler", compiler());

void register_engine_module(Registry& r) { register_this_module(r); }

}  // namespace furrow
