# Non-rigid registration (optimal-step NICP with a k-d tree; paper 6.1):
# plain Eigen + nanoflann, no engine dependency.
add_library(furrow_registration STATIC nonrigid_icp.cpp surface_locator.cpp vertex_normals.cpp)
target_include_directories(furrow_registration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_registration PUBLIC Eigen3::Eigen PRIVATE furrow_bilinear fmt::fmt)
