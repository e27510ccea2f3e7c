add_library(furrow_noise STATIC fractal_noise.cpp)
target_include_directories(furrow_noise PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_noise PUBLIC Eigen3::Eigen)
