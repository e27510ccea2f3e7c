# Capture folders: format, synthetic captures, ingest (OpenCV video I/O; no engine dependency).
# libavutil: FFmpeg's log, to count the decoder's errors that OpenCV hides
# (OpenCV's video I/O links the same library; Debian's libavutil-dev).
pkg_check_modules(AVUTIL REQUIRED IMPORTED_TARGET libavutil)
add_library(furrow_capture STATIC capture.cpp decoder_log.cpp synthetic_capture.cpp)
target_include_directories(furrow_capture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_capture
  PUBLIC furrow_geometry opencv_core
  PRIVATE furrow_mesh_io furrow_face_model furrow_wrinkles furrow_render furrow_video_io yaml-cpp fmt::fmt opencv_imgproc opencv_videoio PkgConfig::AVUTIL)
