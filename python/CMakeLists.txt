# The `ssli` Python package (python/README.md): the extension module
# _ssli built from the same static libraries as the command line, and the
# pure-Python package around it, laid out as ${CMAKE_BINARY_DIR}/python/ssli
# so that `PYTHONPATH=build/python /usr/bin/python3 -c "import ssli"` works.
#
# Built for /usr/bin/python3, the interpreter with Debian's numpy and torch.
# Baseline x86-64 like every Ceres/FCL-facing target (never -march=native,
# ../shared/BUILD_NOTES.md); the native kernels stay in ssli_nets_kernels.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pybind11_add_module(_ssli MODULE ${binding_sources})
target_include_directories(_ssli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_ssli PRIVATE ssli_solver ssli_metrics ssli_interact ssli_io ssli_nets
                      glog::glog)
set_target_properties(_ssli PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/ssli)

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ssli/*.py)
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/ssli/${name} COPYONLY)
endforeach()
