# The engine: value types, node API, YAML loader, validation, planner,
# scheduler (oneTBB flow graph), cache, run records and plugin loading.
# A shared library so that plugins and the runner share one registry.

# Git revision, regenerated at every build (written only when it changes).
add_custom_target(furrow_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/graph/build_info.h
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/graph/build_info.h)

add_library(furrow_graph SHARED
  api/hash.cpp api/value.cpp api/params.cpp api/node.cpp api/registry.cpp api/picture_makers.cpp load/diagnostics.cpp
  load/yaml_loader.cpp load/picture_chain.cpp load/yaml_params.cpp load/yaml_sweep.cpp load/yaml_resources.cpp load/validate.cpp load/static_facts.cpp run/plan.cpp run/job_split.cpp run/rank_task.cpp run/rank_processes.cpp run/rank_worker.cpp run/shard.cpp store/cache.cpp store/cache_entry.cpp store/frame_pack.cpp store/pack_index.cpp store/key_lock.cpp store/run_lease.cpp store/group_cache.cpp run/scheduler.cpp run/timeline.cpp run/progress.cpp
  run/run_record.cpp run/explain.cpp run/dot_views.cpp api/plugin.cpp api/plugin_marker.cpp api/engine_module.cpp
  api/types/basic.cpp api/types/matrix.cpp
  api/types/sequence.cpp api/types/metrics.cpp)
add_dependencies(furrow_graph furrow_build_info)
target_include_directories(furrow_graph PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(furrow_graph
  PUBLIC furrow_io TBB::tbb Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp PkgConfig::XXHASH ${CMAKE_DL_LIBS})
