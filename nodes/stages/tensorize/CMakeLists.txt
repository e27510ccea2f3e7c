# Tensorization: per-vertex values <-> UV maps (OpenMesh + Eigen, no engine dependency).
add_library(furrow_tensorize STATIC uv_fit.cpp uv_map.cpp key_wrinkles.cpp normal_map.cpp static_skin.cpp)
target_include_directories(furrow_tensorize PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_tensorize PUBLIC furrow_geometry)
