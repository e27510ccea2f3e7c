# The built-in node types: thin adapters from the engine's ports and params to
# the stage libraries, one folder per node namespace. One shared library,
# furrow_nodes, that the runner and tests link.
add_library(furrow_nodes SHARED
  builtin_module.cpp
  shared/shared_fit.cpp
  shared/animation_params.cpp
  shared/subject_inputs.cpp
  bilinear/bilinear_nodes.cpp
  bilinear/fit_nodes.cpp
  bilinear/neutral_frame_node.cpp
  bilinear/reconstruct_node.cpp
  capture/capture_nodes.cpp
  capture/frame_from_mesh_node.cpp
  capture/split_subjects_node.cpp
  face/face_model_nodes.cpp
  face/face_grid_node.cpp
  face/expression_animation_node.cpp
  face/landmarks_node.cpp
  face/wrinkle_node.cpp
  image/caption_node.cpp
  image/image_layout_nodes.cpp
  map/noise_node.cpp
  map/animated_wrinkles_node.cpp
  map/region_gain_node.cpp
  map/static_skin_node.cpp
  matrix/matrix_nodes.cpp
  mesh/mesh_nodes.cpp
  mesh/displace_node.cpp
  mesh/head_node.cpp
  mesh/mesh_distance_node.cpp
  mesh/mesh_frame_change_node.cpp
  mesh/mesh_gltf_node.cpp
  mesh/mesh_kept_depth_node.cpp
  mesh/mesh_patterns_node.cpp
  mesh/mesh_pieces_nodes.cpp
  mesh/mesh_region_gain_node.cpp
  mesh/mesh_region_wrinkles_node.cpp
  mesh/morph_animation_node.cpp
  mesh/registration_node.cpp
  mesh/subdivision_node.cpp
  metrics/metrics_nodes.cpp
  render/render_mesh_node.cpp
  render/face_regions_picture_node.cpp
  seq/sequence_nodes.cpp
  seq/split_node.cpp
  tensor/tensorize_nodes.cpp
  transfer/transfer_nodes.cpp
  transfer/wrinkle_transfer_node.cpp
  wrinkles/realism_node.cpp)
target_link_libraries(furrow_nodes PUBLIC furrow_graph furrow_values furrow_geometry
  PRIVATE furrow_noise furrow_mesh_io furrow_face_model furrow_wrinkles furrow_render furrow_tensorize furrow_bilinear
          furrow_subdivision furrow_registration furrow_transfer furrow_performance furrow_capture
          furrow_image_codec opencv_core opencv_imgproc)
if(FURROW_WITH_TORCH)
  target_compile_definitions(furrow_nodes PRIVATE FURROW_LEARNING_MODULE=1)
endif()
