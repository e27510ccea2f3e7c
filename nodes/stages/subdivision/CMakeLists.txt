# Adaptive Loop subdivision with red-green closure (paper section 6.3):
# plain Eigen, no engine dependency.
add_library(furrow_subdivision STATIC adaptive_loop.cpp)
target_include_directories(furrow_subdivision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_subdivision PUBLIC furrow_geometry PRIVATE fmt::fmt)
