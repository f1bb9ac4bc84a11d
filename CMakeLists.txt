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

# scripts/sanitize: io/ (every reader of untrusted files) and its tests under
# AddressSanitizer + UBSan, plus the libFuzzer targets of tests/fuzz (clang;
# docs/reliability.md). Only io/ is configured: it fits the CI budget.
option(SSLI_SANITIZE "ASan+UBSan build of io/ and its tests, with libFuzzer targets (clang)" OFF)
if(SSLI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(io)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests/io)
  add_subdirectory(tests/fuzz)
  return()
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
add_subdirectory(bench)
