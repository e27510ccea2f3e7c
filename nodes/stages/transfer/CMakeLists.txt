# Deformation transfer (Sumner & Popović; the paper's Eq. 11, 14, 15) and
# Sumner's triangle correspondence: plain Eigen, no engine dependency.
add_library(furrow_transfer STATIC deformation_check.cpp deformation_transfer.cpp expression_transfer.cpp sumner_correspondence.cpp wrinkle_transfer.cpp wrinkle_sequence.cpp realtime_wrinkles.cpp)
target_include_directories(furrow_transfer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_transfer PUBLIC Eigen3::Eigen furrow_registration PRIVATE furrow_tensorize fmt::fmt)
