# Node libraries loaded at run time (see graph/plugin.h).
add_subdirectory(mapops)
