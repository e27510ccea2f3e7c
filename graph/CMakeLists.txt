# The engine: value types, node API, YAML loader, validation, planner,
# scheduler (oneTBB flow graph), cache, run records and plugin loading.
# A shared library so that plugins and the runner share one registry.

# Git revision, regenerated at every build (written only when it changes).
add_custom_target(furrow_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/graph/build_info.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/graph/build_info.h)

add_library(furrow_graph SHARED
  hash.cpp value.cpp params.cpp node.cpp registry.cpp diagnostics.cpp
  yaml_loader.cpp yaml_params.cpp yaml_sweep.cpp yaml_resources.cpp validate.cpp static_facts.cpp plan.cpp job_split.cpp shard.cpp cache.cpp cache_entry.cpp frame_pack.cpp pack_index.cpp key_lock.cpp scheduler.cpp timeline.cpp progress.cpp
  run_record.cpp explain.cpp dot_views.cpp plugin.cpp plugin_marker.cpp engine_module.cpp
  types/basic.cpp types/matrix.cpp
  types/sequence.cpp types/metrics.cpp)
add_dependencies(furrow_graph furrow_build_info)
target_include_directories(furrow_graph PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(furrow_graph
  PUBLIC furrow_io TBB::tbb Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp PkgConfig::XXHASH ${CMAKE_DL_LIBS})
