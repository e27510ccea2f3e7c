# Performances: blendshape weight tracks captured elsewhere (an ARKit CSV in
# the Live Link Face layout, a glTF clip), read and resampled as plain data; no engine dependency.
add_library(furrow_performance STATIC arkit_csv.cpp track_to_expressions.cpp performance_file.cpp keyframe_track.cpp)
target_include_directories(furrow_performance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_performance PUBLIC Eigen3::Eigen PRIVATE furrow_mesh_io furrow_face_model fmt::fmt)
