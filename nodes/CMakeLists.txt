# Built-in stages. Each folder holds the stage's algorithm as a plain library
# (no engine dependency) and a thin node adapter; the adapters are collected
# into one shared library, furrow_nodes, that the runner and tests link.
# values/ holds the value types the stages exchange beyond the engine's own
# (mesh, float map, image, video); furrow_nodes carries them too, so a plugin
# that takes or gives them links furrow_nodes.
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

add_library(furrow_nodes SHARED
  builtin_module.cpp
  values/mesh.cpp
  values/float_map.cpp
  values/exr_file.cpp
  values/image.cpp
  values/video.cpp
  values/gltf_file.cpp
  core/sequence_nodes.cpp
  core/metrics_nodes.cpp
  core/split_node.cpp
  core/matrix_nodes.cpp
  noise/noise_node.cpp
  mesh_io/mesh_nodes.cpp
  mesh_io/mesh_gltf_node.cpp
  mesh_io/mesh_distance_node.cpp
  mesh_io/mesh_kept_depth_node.cpp
  mesh_io/mesh_patterns_node.cpp
  mesh_io/mesh_pieces_nodes.cpp
  mesh_io/mesh_region_gain_node.cpp
  mesh_io/mesh_region_wrinkles_node.cpp
  mesh_io/mesh_frame_change_node.cpp
  values/mesh_properties.cpp
  values/face_model_value.cpp
  face_model/face_model_nodes.cpp
  face_model/head_node.cpp
  face_model/face_grid_node.cpp
  face_model/expression_animation_node.cpp
  performance/morph_animation_node.cpp
  performance/animation_params.cpp
  wrinkles/wrinkle_node.cpp
  wrinkles/realism_node.cpp
  render/render_nodes.cpp
  render/face_regions_picture_node.cpp
  render/caption_node.cpp
  tensorize/tensorize_nodes.cpp
  tensorize/shared_fit.cpp
  tensorize/animated_wrinkles_node.cpp
  tensorize/region_gain_node.cpp
  tensorize/static_skin_node.cpp
  values/bilinear_value.cpp
  bilinear/bilinear_nodes.cpp
  bilinear/fit_nodes.cpp
  values/face_frame_value.cpp
  capture/capture_nodes.cpp
  capture/frame_from_mesh_node.cpp
  capture/split_subjects_node.cpp
  subdivision/subdivision_node.cpp
  registration/registration_node.cpp
  registration/landmarks_node.cpp
  transfer/transfer_nodes.cpp
  transfer/wrinkle_transfer_node.cpp
  bilinear/reconstruct_node.cpp
  bilinear/neutral_frame_node.cpp)
target_link_libraries(furrow_nodes PUBLIC furrow_graph furrow_base
  PRIVATE furrow_noise furrow_mesh_io furrow_face_model furrow_wrinkles furrow_render furrow_tensorize furrow_bilinear furrow_subdivision furrow_registration furrow_transfer furrow_performance
          furrow_image_codec opencv_core opencv_imgproc OpenEXR::OpenEXR)

# The stages that write or decode video files (capture.synthesize,
# capture.ingest, video.encode) and the run page's WebM re-encoding are the
# video module, loaded when a graph names one of them: OpenCV's video I/O
# costs about 0.2 s and 245 shared libraries at start-up (nodes/video/).
add_library(furrow_video_nodes SHARED video_module.cpp video/video_node.cpp video/capture_video_nodes.cpp)
target_link_libraries(furrow_video_nodes PUBLIC furrow_nodes PRIVATE furrow_capture furrow_video_io furrow_render
  furrow_face_model furrow_wrinkles furrow_mesh_io fmt::fmt)
target_link_options(furrow_video_nodes PRIVATE -Wl,--no-undefined)
set_target_properties(furrow_video_nodes PROPERTIES PREFIX "" OUTPUT_NAME video
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/furrow/modules)

# The learning stages are a module of their own, loaded when a graph names
# one of their types: libtorch costs 0.7 s and 160 MB at start-up, which
# validate, explain and graphs without learning should not pay. A shared
# library (not a MODULE) so the learning tests can link it too: one copy of
# the code in a process, however it was loaded.
if(FURROW_WITH_TORCH)
  add_library(furrow_learning_nodes SHARED learning/learning_module.cpp learning/learning_values.cpp learning/vae_nodes.cpp
    learning/wen_nodes.cpp learning/evaluate_node.cpp)
  target_link_libraries(furrow_learning_nodes PUBLIC furrow_nodes PRIVATE furrow_learning opencv_core ${TORCH_LIBRARIES})
  target_link_options(furrow_learning_nodes PRIVATE -Wl,--no-undefined)
  set_target_properties(furrow_learning_nodes PROPERTIES PREFIX "" OUTPUT_NAME learning
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/furrow/modules)
  target_compile_definitions(furrow_nodes PRIVATE FURROW_LEARNING_MODULE=1)
endif()
