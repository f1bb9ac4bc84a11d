include(GoogleTest)
add_subdirectory(io)
add_subdirectory(interact)
add_subdirectory(nets)
add_subdirectory(cli)
add_subdirectory(metrics)
add_subdirectory(losses)
add_subdirectory(solver)
add_subdirectory(study)
add_subdirectory(tools)
add_subdirectory(python)
add_subdirectory(mpi)
# libFuzzer targets: clang sanitizer builds only (scripts/sanitize).
if(SSLI_SANITIZE)
  add_subdirectory(fuzz)
endif()

# The tree is formatted as .clang-format says (docs/design.md, code style):
# scripts/check_format names each file and line that would change.
add_test(NAME style.clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_format
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
