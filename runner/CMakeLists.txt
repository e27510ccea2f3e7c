# The run page (runner/report/): its HTML, CSS and JavaScript compiled in.
set(FURROW_REPORT_ASSETS
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.css
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/report.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/viewer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/pick.html
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/pick.js
  ${CMAKE_CURRENT_SOURCE_DIR}/report/assets/view_turns.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${FURROW_REPORT_ASSETS}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_assets.cmake
  DEPENDS ${FURROW_REPORT_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/report/embed_assets.cmake
  COMMENT "Embedding the run page's assets"
  VERBATIM)
add_library(furrow_report STATIC
  report/report.cpp report/graph_drawing.cpp report/page_text.cpp report/mesh_preview.cpp report/media.cpp report/base64.cpp report/three_vendor.cpp report/pick_page.cpp process.cpp
  diff/run_diff.cpp diff/diff_page.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
target_include_directories(furrow_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_report PUBLIC furrow_nodes furrow_graph PRIVATE furrow_mesh_io furrow_face_model furrow_image_codec
  opencv_core opencv_imgproc)

add_executable(furrow main.cpp run_command.cpp graph_setup.cpp info_commands.cpp cache_commands.cpp
  job_command.cpp rank_command.cpp status_command.cpp slurm_client.cpp slurm_submit.cpp slurm_watch.cpp slurm_run.cpp
  cluster_records.cpp report_command.cpp pick_command.cpp diff_command.cpp)
target_link_libraries(furrow PRIVATE furrow_report furrow_nodes furrow_graph CLI11::CLI11)
add_dependencies(furrow furrow_video_nodes)  # loaded when a graph names a video node type or the run page has a video
if(FURROW_WITH_TORCH)
  add_dependencies(furrow furrow_learning_nodes)  # loaded when a graph names a learning node type
endif()
