# nets/: the reverse-mode tape, ops, layers and the SSL-Interactions network.
# Hot kernels live in nets/kernels (native SIMD, raw-array boundary).
add_subdirectory(kernels)
find_package(OpenMP REQUIRED COMPONENTS CXX)
ssli_library(ssli_nets DEPS ssli_io ssli_nets_kernels glog::glog Eigen3::Eigen OpenMP::OpenMP_CXX)

# bench/CMakeLists.txt links every benchmark against ssli_tools, ssli_interact
# and ssli_io only; the nets benchmarks (bench/nets_*_bench.cc) also need
# ssli_nets. bench/ is configured after this folder, so the link is deferred
# to the end of the top-level CMakeLists.txt.
function(ssli_link_nets_benchmarks)
  file(GLOB nets_bench_sources ${PROJECT_SOURCE_DIR}/bench/nets_*_bench.cc)
  foreach(src ${nets_bench_sources})
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE ssli_nets)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL ssli_link_nets_benchmarks)
