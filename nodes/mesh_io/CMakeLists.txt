# Mesh file formats as a plain library (OpenMesh only, no engine dependency).
add_library(furrow_mesh_io STATIC polygon_soup.cpp orient_triangles.cpp obj_reader.cpp obj_writer.cpp ply_reader.cpp ply_writer.cpp mesh_file.cpp)
target_include_directories(furrow_mesh_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_mesh_io PUBLIC furrow_base PRIVATE fmt::fmt)
