# libFuzzer targets, one per loader of outside files (make fuzz builds them
# with clang into build-fuzz, with AddressSanitizer and UBSan, and runs each
# for a bounded time from the seed corpus that scripts/fuzz.sh gathers).
function(furrow_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

furrow_fuzzer(fuzz_obj fuzz_obj.cpp)
target_link_libraries(fuzz_obj PRIVATE furrow_mesh_io)
furrow_fuzzer(fuzz_ply fuzz_ply.cpp)
target_link_libraries(fuzz_ply PRIVATE furrow_mesh_io)
furrow_fuzzer(fuzz_npy fuzz_npy.cpp)
target_link_libraries(fuzz_npy PRIVATE furrow_geometry)
furrow_fuzzer(fuzz_capture fuzz_capture.cpp)
target_link_libraries(fuzz_capture PRIVATE furrow_capture)
furrow_fuzzer(fuzz_graph fuzz_graph.cpp)
target_link_libraries(fuzz_graph PRIVATE furrow_graph)
