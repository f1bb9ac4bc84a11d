file(GLOB ssli_bin_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(ssli ${ssli_bin_sources})
target_link_libraries(ssli PRIVATE ssli_tools ssli_study ssli_solver ssli_metrics ssli_interact ssli_io gflags glog::glog)
