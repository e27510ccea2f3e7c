# Face models as plain data (no engine dependency): the linear model, the
# procedural default, and readers for ICT-FaceKit and FaceWarehouse.
add_library(furrow_face_model STATIC face_model.cpp face_regions.cpp region_comparison.cpp region_gain_check.cpp expression_animation.cpp procedural_face.cpp procedural_head.cpp ict_facekit.cpp facewarehouse.cpp landmark_file.cpp)
target_include_directories(furrow_face_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_face_model PUBLIC furrow_geometry PRIVATE furrow_mesh_io fmt::fmt nlohmann_json::nlohmann_json)
