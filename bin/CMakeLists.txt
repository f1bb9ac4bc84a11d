file(GLOB ssli_bin_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(ssli ${ssli_bin_sources})
target_link_libraries(ssli PRIVATE ssli_tools ssli_study ssli_solver ssli_metrics ssli_interact ssli_io gflags glog::glog)

# `ssli --version` (bin/version.h): the git commit, refreshed at every build.
set(SSLI_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/ssli_git_commit.h)
add_custom_target(ssli_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${SSLI_GIT_COMMIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${SSLI_GIT_COMMIT_HEADER}
  COMMENT "git commit for ssli --version")
add_dependencies(ssli ssli_git_commit)
target_include_directories(ssli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(ssli PRIVATE SSLI_VERSION="${PROJECT_VERSION}"
                                        SSLI_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
