# Built-in stages. Each folder holds the stage's algorithm as a plain library
# (no engine dependency) and a thin node adapter; the adapters are collected
# into one shared library, furrow_nodes, that the runner and tests link.
add_subdirectory(noise)
add_subdirectory(mesh_io)
add_subdirectory(face_model)
add_subdirectory(render)
add_subdirectory(wrinkles)

add_library(furrow_nodes SHARED
  builtin_module.cpp
  core/sequence_nodes.cpp
  core/metrics_nodes.cpp
  noise/noise_node.cpp)
target_link_libraries(furrow_nodes PUBLIC furrow_graph PRIVATE furrow_noise)
