# The domain, in four layers (docs/architecture.md, "The layers"); each
# includes only those before it, which scripts/check-layers.sh checks:
#   stages/    the algorithms, one engine-free static library per stage;
#   values/    the domain value types (libfurrow_values.so), what plugins link;
#   adapters/  the built-in node types, one folder per namespace (mesh/ holds
#              every mesh.* type), and shared/ for what several of them read
#              (libfurrow_nodes.so, which the runner and tests link);
#   modules/   the node types loaded only when a graph names one: video
#              (OpenCV's video I/O) and learning (libtorch).
add_subdirectory(stages)
add_subdirectory(values)
add_subdirectory(adapters)
add_subdirectory(modules)
