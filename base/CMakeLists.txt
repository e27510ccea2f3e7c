# The bottom room, under the engine and every stage: the triangle-mesh kernel
# (OpenMesh, per-corner UVs), the same mesh as plain arrays, its boundary loops and connected pieces
# (and the rigid motion that carries pieces with the face), vertex normals,
# a low-pass filter for fields on a surface and its per-vertex strain between two poses, the kept-depth measure (header only), a face's size and facing from its landmarks, the 24 axis-aligned rotations, similarity transforms, and the two file primitives everything writes with
# (atomic whole-file writes, .npy arrays). No engine dependency and no stage:
# a library here includes nothing outside base/.
# The file primitives alone (no mesh, no OpenMesh): what the engine links.
add_library(furrow_io STATIC atomic_file.cpp file_extension.cpp npy.cpp)
target_include_directories(furrow_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_io PRIVATE fmt::fmt)

add_library(furrow_base STATIC mesh_arrays.cpp box_rotations.cpp face_facing.cpp boundary_loops.cpp mesh_pieces.cpp piece_motion.cpp vertex_normals.cpp face_size.cpp similarity.cpp surface_low_pass.cpp surface_strain.cpp)
target_include_directories(furrow_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_base PUBLIC furrow_io OpenMeshCore Eigen3::Eigen PRIVATE fmt::fmt)

# PNG and JPEG on libpng and libjpeg-turbo (image_codec.h says why not OpenCV's imgcodecs).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(furrow_image_codec STATIC image_codec.cpp)
target_include_directories(furrow_image_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_image_codec PRIVATE PNG::PNG JPEG::JPEG fmt::fmt)
