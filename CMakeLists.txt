# ssli: interactive trajectory prediction with interaction pretext tasks.
# One library target per top-level folder; a folder depends only on folders
# below it (io <- interact <- nets <- losses <- solver <- study <- bin; metrics
# uses io and interact; study uses solver and metrics). See
# docs/build_stack.md for the Debian stack facts.
cmake_minimum_required(VERSION 3.25)
project(ssli VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(gflags REQUIRED)
find_package(glog 0.6 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
# Optional: data-parallel training and evaluation under mpirun (solver/rank_group.h).
find_package(MPI COMPONENTS C)
set(SSLI_HAVE_MPI ${MPI_C_FOUND})

include(cmake/SsliLibrary.cmake)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# scripts/sanitize: the whole tree and its tests under AddressSanitizer +
# UBSan (clang, -fno-sanitize-recover=undefined: any report fails its test),
# plus the libFuzzer targets of tests/fuzz; no benchmarks (docs/reliability.md
# lists what runs and what is excluded, tests/fuzz/README.md the targets).
option(SSLI_SANITIZE "ASan+UBSan build of the whole tree and its tests, with libFuzzer targets (clang)" OFF)
if(SSLI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  # The shared ASan runtime, found through an rpath: the Python module
  # (python/) loads into an uninstrumented /usr/bin/python3, which must
  # LD_PRELOAD that runtime, and the `ssli` it runs inherits the preload; a
  # statically linked runtime would then be a second, incompatible one.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                  OUTPUT_VARIABLE SSLI_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(asan_runtime_dir ${SSLI_ASAN_RUNTIME} DIRECTORY)
  add_link_options(-fsanitize=address,undefined -shared-libasan
                   -Wl,-rpath,${asan_runtime_dir})
  # No link-time optimisation (pybind11 would add thin LTO to the module).
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

add_subdirectory(io)
add_subdirectory(interact)
add_subdirectory(nets)
add_subdirectory(losses)
add_subdirectory(solver)
add_subdirectory(metrics)
add_subdirectory(study)
add_subdirectory(tools)
add_subdirectory(bin)
add_subdirectory(python)

enable_testing()
add_subdirectory(tests)
if(NOT SSLI_SANITIZE)
  add_subdirectory(bench)
endif()
