# Writes OUT (a C++ header) with the source tree's git commit, at build time so
# that a new commit needs no reconfigure. OUT is left untouched when the text
# is unchanged, so nothing recompiles then. No git or no
# repository (a source tarball): "unknown".
#   cmake -DSOURCE_DIR=... -DOUT=.../ssli_git_commit.h -P GitCommit.cmake
cmake_minimum_required(VERSION 3.25)
execute_process(COMMAND git -C ${SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE SSLI_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE status ERROR_QUIET)
if(NOT status EQUAL 0 OR SSLI_GIT_COMMIT STREQUAL "")
  set(SSLI_GIT_COMMIT unknown)
endif()
set(content "#pragma once\n#define SSLI_GIT_COMMIT \"${SSLI_GIT_COMMIT}\"\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL content)
  file(WRITE ${OUT} "${content}")
endif()
