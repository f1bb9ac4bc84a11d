# The Python binding (python/, README "From Python"): each test file is one
# pytest run against the built module and the `ssli` command line. pytest's
# exit status 5 ("no tests collected") fails the test like any other, so a
# file whose tests vanish cannot pass silently.
set(python_test_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
  "SSLI_BIN=$<TARGET_FILE:ssli>"
  "SSLI_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "OMP_NUM_THREADS=1"
  "PYTHONDONTWRITEBYTECODE=1")
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${python_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -o console_output_style=classic
                   ${test_file})
  set_tests_properties(python.${name} PROPERTIES
    ENVIRONMENT "${python_test_env}" TIMEOUT 300 LABELS python)
endforeach()
