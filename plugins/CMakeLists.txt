# Node libraries loaded at run time (see graph/api/plugin.h).
add_subdirectory(mapops)
