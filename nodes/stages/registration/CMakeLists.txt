# Non-rigid registration (optimal-step NICP with a k-d tree; paper 6.1):
# plain Eigen + nanoflann, no engine dependency. Its sparse Cholesky is
# CHOLMOD's supernodal one (libsuitesparse-dev): the NICP normal matrix is
# made of dense 4 × 4 blocks, which a supernodal factorization handles with
# BLAS, several times faster than Eigen's simplicial LDLᵀ on dense targets.
add_library(furrow_registration STATIC align_unmarked.cpp articulate_reference.cpp complete_landmarks.cpp marker_frame.cpp nonrigid_icp.cpp)
target_include_directories(furrow_registration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_registration PUBLIC furrow_geometry PRIVATE fmt::fmt)
