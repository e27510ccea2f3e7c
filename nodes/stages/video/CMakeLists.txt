# Video files on OpenCV's video I/O (no engine dependency): Motion-JPEG AVI
# writing and WebM re-encoding. OpenCV's video I/O (with imgcodecs, FFmpeg
# and GDAL behind it) costs about 0.2 s and 245 shared libraries to load, so
# only the video module (nodes/modules/video/video_module.cpp) links it, never the rest of
# Furrow.
add_library(furrow_video_io STATIC video_encoding.cpp webm_transcode.cpp)
target_include_directories(furrow_video_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_video_io PUBLIC furrow_geometry opencv_core opencv_videoio PRIVATE opencv_imgproc fmt::fmt)
