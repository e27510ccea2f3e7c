# mapops: float-map operations as a plugin. The algorithms (map_ops.cpp) are a
# plain static library; nodes.cpp adapts them to the engine.
add_library(furrow_map_ops STATIC map_ops.cpp)
target_include_directories(furrow_map_ops PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_map_ops PUBLIC Eigen3::Eigen opencv_core opencv_imgproc)

furrow_add_plugin(mapops nodes.cpp)
target_link_libraries(mapops PRIVATE furrow_map_ops furrow_values)  # the float_map value type, not the adapters
