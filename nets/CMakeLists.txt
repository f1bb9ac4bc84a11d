# nets/: the reverse-mode tape, ops, layers and the SSL-Interactions network.
# interact for the pretext-task table (interact/pretext_tasks.h).
# Hot kernels live in nets/kernels (native SIMD, raw-array boundary).
add_subdirectory(kernels)
find_package(OpenMP REQUIRED COMPONENTS CXX)
ssli_library(ssli_nets DEPS ssli_io ssli_interact ssli_nets_kernels glog::glog Eigen3::Eigen OpenMP::OpenMP_CXX)

