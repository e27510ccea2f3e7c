# The stages' algorithms: one static library per stage, plain Eigen/OpenMesh
# in and out, no engine dependency (scripts/check-layers.sh keeps it so).
# A stage library may build on base/ and on other stages, without a cycle.
add_subdirectory(noise)
add_subdirectory(mesh_io)
add_subdirectory(face_model)
add_subdirectory(render)
add_subdirectory(wrinkles)
add_subdirectory(tensorize)
add_subdirectory(bilinear)
add_subdirectory(video)
add_subdirectory(capture)
if(FURROW_WITH_TORCH)
  add_subdirectory(learning)
endif()
add_subdirectory(transfer)
add_subdirectory(subdivision)
add_subdirectory(registration)
add_subdirectory(performance)
