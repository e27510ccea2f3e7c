# Mesh file formats as a plain library (OpenMesh only, no engine dependency).
add_library(furrow_mesh_io STATIC polygon_soup.cpp obj_reader.cpp obj_writer.cpp ply_reader.cpp ply_writer.cpp mesh_file.cpp
  glb_container.cpp meshopt_gltf.cpp gltf_reader.cpp gltf_writer.cpp)
target_include_directories(furrow_mesh_io PUBLIC ${PROJECT_SOURCE_DIR})
# glTF: tinygltf parses the scene, meshoptimizer decodes (and encodes) EXT_meshopt_compression.
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
target_link_libraries(furrow_mesh_io PUBLIC furrow_geometry PRIVATE fmt::fmt TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
