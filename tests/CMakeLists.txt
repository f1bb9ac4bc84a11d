include(GoogleTest)
add_subdirectory(io)
add_subdirectory(interact)
add_subdirectory(cli)
