# The native-SIMD kernels of the nets/ tape (see kernels.h): a shared library
# compiled with -march=native and OpenMP whose only interface is raw arrays.
# Hidden visibility keeps its Eigen template instantiations (AVX-512, 64-byte
# alignment) private, so they never replace the baseline x86-64 copies used by
# Ceres/FCL-facing code (docs/build_stack.md).
find_package(OpenMP REQUIRED COMPONENTS CXX)

option(SSLI_NATIVE_KERNELS "Compile the nets/ kernels with -march=native" ON)

file(GLOB kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(ssli_nets_kernels SHARED ${kernel_sources})
target_include_directories(ssli_nets_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ssli_nets_kernels PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
set_target_properties(ssli_nets_kernels PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(ssli_nets_kernels PRIVATE -O3 -Wno-maybe-uninitialized)
if(SSLI_NATIVE_KERNELS)
  target_compile_options(ssli_nets_kernels PRIVATE -march=native)
endif()
# Resolve the library's own symbols inside it, even if an executable happens
# to export a same-named one.
target_link_options(ssli_nets_kernels PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)
