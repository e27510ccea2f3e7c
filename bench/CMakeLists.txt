# `make bench`: engine overhead per node call and per foreach frame, and the
# speed-up of a CPU-bound foreach at --jobs 2 over --jobs 1.
add_executable(furrow-bench-engine engine_bench.cpp)
target_link_libraries(furrow-bench-engine PRIVATE furrow_nodes furrow_graph)
target_compile_definitions(furrow-bench-engine PRIVATE FURROW_TEST_PLUGINS="${CMAKE_BINARY_DIR}/test-plugins")
add_dependencies(furrow-bench-engine furrow_test_nodes mapops)

# `make bench`: section-6 geometry at ~500, 10k and 30k target vertices.
add_executable(furrow-bench-geometry geometry_bench.cpp)
target_link_libraries(furrow-bench-geometry PRIVATE furrow_transfer furrow_subdivision furrow_face_model furrow_mesh_io fmt::fmt)

if(FURROW_WITH_TORCH)  # these three train or run the learned models
  # `make bench`: VAE (128², 256², batch 6) and WEN training throughput.
  add_executable(furrow-bench-learning learning_bench.cpp)
  target_link_libraries(furrow-bench-learning PRIVATE furrow_learning_nodes furrow_nodes furrow_graph)

  # `make bench`: one animation frame through all of section 6 at ~500, 10k and 30k target vertices.
  add_executable(furrow-bench-pipeline pipeline_bench.cpp)
  target_link_libraries(furrow-bench-pipeline PRIVATE furrow_learning_nodes furrow_nodes furrow_graph furrow_transfer furrow_bilinear furrow_face_model
                        furrow_mesh_io furrow_tensorize furrow_wrinkles fmt::fmt)

  # `make bench`: peak RSS of VAE training at 1,000 and 4,000 maps of 256², and 12 and 48 at the paper's 1024².
  add_executable(furrow-bench-memory memory_bench.cpp)
  target_link_libraries(furrow-bench-memory PRIVATE furrow_learning_nodes furrow_nodes furrow_graph fmt::fmt)
endif()
