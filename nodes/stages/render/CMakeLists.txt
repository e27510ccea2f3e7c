# The CPU mesh renderer (OpenMesh + OpenCV, no engine dependency).
add_library(furrow_render STATIC render.cpp picture_settings.cpp caption.cpp)
target_include_directories(furrow_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_render PUBLIC furrow_geometry opencv_core opencv_imgproc PRIVATE fmt::fmt)
