# Writes graph/build_info.h with the version and git revision; touches the
# file only when its content changes, so rebuilding stays incremental.
execute_process(COMMAND git -C ${SRC} rev-parse --short=12 HEAD OUTPUT_VARIABLE REV
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE RC)
if(NOT RC EQUAL 0 OR REV STREQUAL "")
  set(REV "unknown")
else()
  execute_process(COMMAND git -C ${SRC} status --porcelain --untracked-files=no OUTPUT_VARIABLE DIRTY ERROR_QUIET)
  if(NOT DIRTY STREQUAL "")
    set(REV "${REV}-dirty")
  endif()
endif()
set(TEXT "#pragma once\n#define FURROW_VERSION \"${VERSION}\"\n#define FURROW_GIT_REVISION \"${REV}\"\n")
if(EXISTS ${OUT})
  file(READ ${OUT} OLD)
endif()
if(NOT "${OLD}" STREQUAL "${TEXT}")
  file(WRITE ${OUT} "${TEXT}")
endif()
