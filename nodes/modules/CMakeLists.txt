# Node types in modules of their own, loaded when a graph (or a cache entry)
# names one of their types (nodes/adapters/builtin_module.cpp declares them).

# The stages that write or decode video files (capture.synthesize,
# capture.ingest, video.encode) and the run page's WebM re-encoding: OpenCV's
# video I/O costs about 0.2 s and 245 shared libraries at start-up.
add_library(furrow_video_nodes SHARED video/video_module.cpp video/video_node.cpp video/capture_video_nodes.cpp)
target_link_libraries(furrow_video_nodes PUBLIC furrow_nodes PRIVATE furrow_capture furrow_video_io furrow_render
  furrow_face_model furrow_wrinkles furrow_mesh_io fmt::fmt)
target_link_options(furrow_video_nodes PRIVATE -Wl,--no-undefined)
set_target_properties(furrow_video_nodes PROPERTIES PREFIX "" OUTPUT_NAME video
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/furrow/modules)

# The learning stages: libtorch costs 0.7 s and 160 MB at start-up, which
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
endif()
