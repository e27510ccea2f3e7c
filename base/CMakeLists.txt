# The bottom room, under the engine and every stage, in two folders:
# io/ the file primitives everything writes with (atomic whole-file writes,
# folders written in a private attempt folder and published by rename,
# .npy arrays, file extensions, PNG/JPEG codecs), no mesh and no OpenMesh;
# geometry/ the triangle-mesh kernel (OpenMesh, per-corner UVs), the same mesh
# as plain arrays, boundary loops, connected pieces and the rigid motion that
# carries them, vertex normals, consistent orientation, point location on a
# surface, triangle measures, unit ratios, a sparse Cholesky, a low-pass
# filter and per-vertex strain on a surface, the kept-depth measure, a face's
# size and facing, the 24 axis-aligned rotations and similarity transforms.
# No engine dependency and no stage: a file here includes only base/.
# The file primitives alone (no mesh, no OpenMesh): what the engine links.
add_library(furrow_io STATIC io/atomic_file.cpp io/file_extension.cpp io/npy.cpp io/one_blas_thread.cpp io/free_cores.cpp io/this_process.cpp io/attempt_folder.cpp io/publish_folder.cpp io/stale_view.cpp)
target_include_directories(furrow_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_io PRIVATE fmt::fmt)

add_library(furrow_geometry STATIC
  geometry/mesh_arrays.cpp geometry/box_rotations.cpp geometry/face_facing.cpp geometry/boundary_loops.cpp geometry/mesh_pieces.cpp
  geometry/piece_motion.cpp geometry/vertex_normals.cpp geometry/face_size.cpp geometry/similarity.cpp geometry/surface_low_pass.cpp
  geometry/surface_strain.cpp geometry/orient_triangles.cpp geometry/surface_locator.cpp geometry/triangle_measures.cpp
  geometry/unit_ratio.cpp geometry/sparse_cholesky.cpp)
target_include_directories(furrow_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# The sparse Cholesky on CHOLMOD's supernodal factorization (libsuitesparse-dev;
# dl for the BLAS thread-count symbols it looks up).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(furrow_geometry PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(furrow_geometry PUBLIC furrow_io OpenMeshCore Eigen3::Eigen PRIVATE fmt::fmt ${CHOLMOD_LIBRARY} ${CMAKE_DL_LIBS})

# PNG and JPEG on libpng and libjpeg-turbo (image_codec.h says why not OpenCV's imgcodecs).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(furrow_image_codec STATIC io/image_codec.cpp)
target_include_directories(furrow_image_codec PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_image_codec PRIVATE PNG::PNG JPEG::JPEG fmt::fmt)
