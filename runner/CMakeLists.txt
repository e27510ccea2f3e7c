add_executable(furrow main.cpp run_command.cpp graph_setup.cpp info_commands.cpp cache_commands.cpp
  job_command.cpp status_command.cpp process.cpp slurm_client.cpp slurm_submit.cpp slurm_watch.cpp slurm_run.cpp
  cluster_records.cpp)
target_link_libraries(furrow PRIVATE furrow_nodes furrow_graph CLI11::CLI11)
