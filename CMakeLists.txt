cmake_minimum_required(VERSION 3.22)
project(furrow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# What to build beside the engine, the runner and the stages that need no
# libtorch (cmake -DFURROW_WITH_TORCH=OFF: no vae.*/wen.*/eval.* nodes, so the
# learning graphs do not validate; the rest runs as usual).
option(FURROW_WITH_TORCH "build the learning stages (VAE, WEN, evaluation) on libtorch" ON)
option(FURROW_BUILD_TESTS "build the GoogleTest suites (make test)" ON)
option(FURROW_BUILD_BENCH "build the benchmarks (make bench; only with FURROW_BUILD_TESTS, whose plugin the engine bench runs)" ON)
# make sanitize: everything with AddressSanitizer and UBSan (its own build
# folder). make fuzz: the loaders' libFuzzer targets (clang), sanitized alike.
option(FURROW_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FURROW_FUZZ "build the libFuzzer targets in tests/fuzz (needs clang; implies FURROW_SANITIZE)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Everything lands in build/bin and build/lib so the furrow binary finds its
# plugins at ../lib/furrow/plugins relative to itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(FURROW_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/furrow/plugins)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(FURROW_SANITIZE OR FURROW_FUZZ)
  # Undefined behaviour stops the process (no recover), so a test or a
  # fuzzer run fails on it instead of printing and going on.
  # vptr is left out: oneTBB's flow graph (its headers, instantiated in our
  # scheduler) casts a task to its type as it frees it, which UBSan reports
  # on every run; ASan still sees any use after free there.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FURROW_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(OpenEXR CONFIG REQUIRED)  # float maps as 32-bit EXR (nodes/values/exr_file.cpp)
# libtorch (Debian's libtorch-dev), for the learning stages only.
if(FURROW_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

if(FURROW_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

# A plugin is a MODULE library placed where furrow looks for plugins.
function(furrow_add_plugin name)
  add_library(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE furrow_graph)
  set_target_properties(${name} PROPERTIES
    PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${FURROW_PLUGIN_DIR}
    CXX_VISIBILITY_PRESET hidden)
endfunction()

add_subdirectory(base)
add_subdirectory(graph)
add_subdirectory(nodes)
add_subdirectory(plugins)
add_subdirectory(runner)
if(FURROW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FURROW_BUILD_TESTS)
  add_subdirectory(tests)
  # The engine bench runs the tests' plugin nodes, so the benchmarks come with the tests.
  if(FURROW_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
