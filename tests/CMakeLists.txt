include(GoogleTest)

# Test-only node types (slow, failing, counting) as a plugin, so the CLI
# tests can load them too; plus a plugin built for another ABI and a shared
# library that is not a plugin, for the loader's error paths.
furrow_add_plugin(furrow_test_nodes plugins/test_nodes.cpp)
set_target_properties(furrow_test_nodes PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins)
furrow_add_plugin(furrow_wrong_abi plugins/wrong_abi.cpp)
set_target_properties(furrow_wrong_abi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins)
add_library(furrow_not_a_plugin MODULE plugins/not_a_plugin.cpp)
set_target_properties(furrow_not_a_plugin PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins)

function(furrow_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE furrow_nodes furrow_graph GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FURROW_BIN="${CMAKE_BINARY_DIR}/bin/furrow"
    FURROW_TEST_PLUGINS="${CMAKE_BINARY_DIR}/test-plugins"
    FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} furrow furrow_video_nodes furrow_test_nodes furrow_wrong_abi furrow_not_a_plugin mapops)
  if(FURROW_WITH_TORCH)
    add_dependencies(${name} furrow_learning_nodes)  # loaded at run time when a test names a learning type
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

furrow_test(test_values test_values.cpp)
furrow_test(test_loader test_loader.cpp)
furrow_test(test_scheduler test_scheduler.cpp)
furrow_test(test_job_split test_job_split.cpp)
furrow_test(test_cli test_cli.cpp)
furrow_test(test_invalid_graphs test_invalid_graphs.cpp)
furrow_test(test_algorithms test_algorithms.cpp)
target_link_libraries(test_algorithms PRIVATE furrow_noise furrow_map_ops)
furrow_test(test_mesh_io test_mesh_io.cpp)
target_link_libraries(test_mesh_io PRIVATE furrow_mesh_io)
furrow_test(test_mesh_hygiene test_mesh_hygiene.cpp)
target_link_libraries(test_mesh_hygiene PRIVATE furrow_mesh_io furrow_face_model)
furrow_test(test_skin_wrinkles test_skin_wrinkles.cpp)
target_link_libraries(test_skin_wrinkles PRIVATE furrow_face_model furrow_wrinkles furrow_mesh_io)
furrow_test(test_face_data test_face_data.cpp)
target_link_libraries(test_face_data PRIVATE furrow_face_model furrow_wrinkles furrow_bilinear furrow_tensorize furrow_capture furrow_mesh_io)
if(FURROW_WITH_TORCH)
  furrow_test(test_learning test_learning.cpp)
  # The learning code comes from the learning module, linked (one copy, one
  # training lock, whether the registry or the linker loaded it);
  # libtorch for the tests of the internal network and loss functions.
  target_link_libraries(test_learning PRIVATE furrow_learning_nodes opencv_core ${TORCH_LIBRARIES})
  # One rank of a data-parallel training, started twice by test_learning.
  add_executable(furrow-test-rank learning_rank_main.cpp)
  target_include_directories(furrow-test-rank PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(furrow-test-rank PRIVATE furrow_learning)
  add_dependencies(test_learning furrow-test-rank)
  target_compile_definitions(test_learning PRIVATE FURROW_RANK_BIN="$<TARGET_FILE:furrow-test-rank>")
  furrow_test(test_ranks test_ranks.cpp)
  target_link_libraries(test_ranks PRIVATE fmt::fmt)
endif()
# The cache on sshfs (FUSE over SFTP) mounted twice: network-filesystem runs
# with and without locks across clients (scripts/local-sshfs.sh).
furrow_test(test_network_cache test_network_cache.cpp)
furrow_test(test_transfer test_transfer.cpp)
target_link_libraries(test_transfer PRIVATE furrow_transfer)
furrow_test(test_subdivision test_subdivision.cpp)
target_link_libraries(test_subdivision PRIVATE furrow_subdivision)
furrow_test(test_registration test_registration.cpp)
target_link_libraries(test_registration PRIVATE furrow_registration furrow_face_model furrow_mesh_io furrow_wrinkles)
furrow_test(test_expression_transfer test_expression_transfer.cpp)
target_link_libraries(test_expression_transfer PRIVATE furrow_transfer furrow_face_model furrow_mesh_io)
furrow_test(test_wrinkle_transfer test_wrinkle_transfer.cpp)
target_link_libraries(test_wrinkle_transfer PRIVATE furrow_transfer furrow_face_model furrow_mesh_io)
furrow_test(test_video test_video.cpp)
target_link_libraries(test_video PRIVATE furrow_render furrow_video_io opencv_videoio opencv_imgproc)
furrow_test(test_tensorize test_tensorize.cpp)
target_link_libraries(test_tensorize PRIVATE furrow_face_model furrow_wrinkles furrow_tensorize yaml-cpp)
furrow_test(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE furrow_render furrow_face_model opencv_core)
furrow_test(test_gltf test_gltf.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(test_gltf PRIVATE furrow_mesh_io furrow_face_model furrow_image_codec nlohmann_json::nlohmann_json)
furrow_test(test_arkit_csv test_arkit_csv.cpp)
target_link_libraries(test_arkit_csv PRIVATE furrow_performance)
furrow_test(test_landmarks_found test_landmarks_found.cpp)
target_link_libraries(test_landmarks_found PRIVATE furrow_registration furrow_face_model furrow_mesh_io)
furrow_test(test_mesh_targets test_mesh_targets.cpp)
target_link_libraries(test_mesh_targets PRIVATE furrow_face_model furrow_mesh_io)
# The Slurm executor on a local one-node cluster that each test process
# starts and stops (scripts/local-slurm.sh) with its own folder and ports,
# so ctest may run them side by side.
furrow_test(test_slurm test_slurm.cpp)
furrow_test(test_image_codec test_image_codec.cpp)
target_link_libraries(test_image_codec PRIVATE furrow_image_codec opencv_imgcodecs)
furrow_test(test_exr test_exr.cpp)
target_link_libraries(test_exr PRIVATE opencv_imgcodecs)
# The run page: its data and, in headless Chromium, how it loads and draws.
furrow_test(test_report test_report.cpp)
target_link_libraries(test_report PRIVATE furrow_mesh_io opencv_imgcodecs opencv_imgproc opencv_videoio)

# Code to live in: no function over 80 lines outside the tests
# (scripts/check-function-length.sh, universal-ctags), and the check itself
# finds an 81-line function. Skipped (77) without ctags.
add_test(NAME Code.NoFunctionOver80LinesOutsideTests COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh ${PROJECT_SOURCE_DIR} 80)
add_test(NAME Code.TheFunctionLengthCheckFindsAnOverlongFunction COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-function-length.sh --self-test)
set_tests_properties(Code.NoFunctionOver80LinesOutsideTests Code.TheFunctionLengthCheckFindsAnOverlongFunction PROPERTIES SKIP_RETURN_CODE 77)
# Docs a newcomer walks: every relative link in the README, CHANGELOG and docs/ leads somewhere.
add_test(NAME Docs.EveryRelativeLinkResolves COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-doc-links.sh ${PROJECT_SOURCE_DIR})
# The layer rule over include paths (scripts/check-layers.sh, docs/architecture.md), and the
# check itself names a crossing of each kind.
add_test(NAME Layers.IncludesFollowTheLayerRule COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME Layers.TheCheckNamesEveryKindOfCrossing COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh --self-test)
# The engine links neither OpenMesh nor OpenCV (the video module, which links OpenCV, is flagged: the check can fail).
add_test(NAME Layers.TheEngineLinksNeitherOpenMeshNorOpenCV
         COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-engine-links.sh $<TARGET_FILE:furrow_graph> $<TARGET_FILE:furrow_video_nodes>)
# A plugin links the domain value types (libfurrow_values), not the built-in adapters.
add_test(NAME Layers.APluginLinksTheValuesNotTheAdapters
         COMMAND sh -c "ldd \"$<TARGET_FILE:mapops>\" | grep -q libfurrow_values && ! ldd \"$<TARGET_FILE:mapops>\" | grep -q libfurrow_nodes")
# The node reference (docs/nodes.md) is what furrow describe says, every type with its source
# file; with the learning module built (its types are in the reference).
if(FURROW_WITH_TORCH)
  add_test(NAME Docs.TheNodeReferenceMatchesFurrowDescribe
           COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-node-reference.sh $<TARGET_FILE:furrow>)
endif()
furrow_test(test_node_types test_node_types.cpp)
target_link_libraries(test_node_types PRIVATE opencv_core)  # face frames carry their thumbnails as cv::Mat

# The engine's own suite, on the engine and the test nodes alone (no domain stage linked or loaded).
add_executable(test_engine test_engine.cpp)
target_link_libraries(test_engine PRIVATE furrow_graph GTest::gtest GTest::gtest_main)
target_compile_definitions(test_engine PRIVATE FURROW_ENGINE_ONLY FURROW_TEST_PLUGINS="${CMAKE_BINARY_DIR}/test-plugins"
                                               FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_engine furrow_test_nodes)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60)
add_test(NAME Layers.TheEngineSuiteLinksNoStage
         COMMAND sh -c "ldd \"$<TARGET_FILE:test_engine>\" | grep -q libfurrow_graph && ! ldd \"$<TARGET_FILE:test_engine>\" | grep -q libfurrow_nodes")
