# The bilinear face model (N-mode SVD) and its fitting (Eigen only, no engine dependency).
add_library(furrow_bilinear STATIC bilinear_model.cpp fit.cpp)
target_include_directories(furrow_bilinear PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_bilinear PUBLIC furrow_base)
