# The bilinear face model (N-mode SVD) and its fitting (Eigen only, no engine dependency).
# face_tensor: the data tensor from a linear face model (links furrow_face_model).
add_library(furrow_bilinear STATIC bilinear_model.cpp fit.cpp face_tensor.cpp)
target_include_directories(furrow_bilinear PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_bilinear PUBLIC furrow_geometry furrow_face_model PRIVATE fmt::fmt)
