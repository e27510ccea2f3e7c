add_executable(furrow main.cpp run_command.cpp info_commands.cpp cache_commands.cpp)
target_link_libraries(furrow PRIVATE furrow_nodes furrow_graph CLI11::CLI11)
