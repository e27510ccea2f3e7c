# Strain-driven ground-truth wrinkles (Eigen/OpenMesh, no engine dependency).
add_library(furrow_wrinkles STATIC strain_wrinkles.cpp skin_layout.cpp wrinkle_realism.cpp)
target_include_directories(furrow_wrinkles PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_wrinkles PUBLIC furrow_geometry furrow_face_model PRIVATE furrow_noise)
