# The kernels of the nets/ tape (see kernels.h): shared libraries whose only
# interface is raw arrays. Hidden visibility keeps their Eigen and standard
# library instantiations private, so they never replace the baseline x86-64
# copies used by Ceres/FCL-facing code (docs/build_stack.md).
#
# A portable build: nothing is compiled with -march=native. The ISA sources
# are built twice, for x86-64-v3 (AVX2 + FMA, the baseline) and x86-64-v4
# (AVX-512), each into a library of its own (isa_kernels.h explains why);
# ssli_nets_kernels (x86-64-v3) picks one at run time and sends float
# products to oneDNN, which picks its own ISA at run time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
# oneDNN (Debian's libdnnl-dev). Found by hand: its CMake config also
# requires the OpenCL headers and loader, which the CPU engine never uses.
find_library(SSLI_DNNL_LIBRARY dnnl REQUIRED)
find_path(SSLI_DNNL_INCLUDE_DIR oneapi/dnnl/dnnl.hpp REQUIRED)

set(isa_sources bfloat16.cc elementwise.cc group_norm.cc sequence.cc thin_gemm.cc)
list(TRANSFORM isa_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

function(ssli_hidden_kernel_library name)
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -O3 -Wno-maybe-uninitialized)
  # Resolve the library's own symbols inside it, even if another library
  # or the executable exports a same-named one.
  target_link_options(${name} PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)
  target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
endfunction()

# ssli_isa_kernels(ISA MARCH FLAGS...): the ISA sources for one instruction set.
function(ssli_isa_kernels isa march)
  set(name ssli_nets_kernels_${isa})
  add_library(${name} SHARED ${isa_sources})
  ssli_hidden_kernel_library(${name})
  target_compile_definitions(${name} PRIVATE SSLI_KERNEL_ISA=${isa})
  target_compile_options(${name} PRIVATE -march=${march} ${ARGN})
endfunction()
ssli_isa_kernels(x86_64_v3 x86-64-v3)
# Zen 4/5 and Intel server cores run 512-bit vectors at full rate.
ssli_isa_kernels(x86_64_v4 x86-64-v4 -mprefer-vector-width=512)

add_library(ssli_nets_kernels SHARED gemm.cc isa_dispatch.cc threading.cc)
ssli_hidden_kernel_library(ssli_nets_kernels)
target_compile_options(ssli_nets_kernels PRIVATE -march=x86-64-v3)
target_include_directories(ssli_nets_kernels SYSTEM PRIVATE ${SSLI_DNNL_INCLUDE_DIR})
target_link_libraries(ssli_nets_kernels PRIVATE Eigen3::Eigen ${SSLI_DNNL_LIBRARY}
  ssli_nets_kernels_x86_64_v3 ssli_nets_kernels_x86_64_v4)
