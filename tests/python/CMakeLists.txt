# The Python binding (python/, python/README.md): each test file is one
# pytest run against the built module and the `ssli` command line. pytest's
# exit status 5 ("no tests collected") fails the test like any other, so a
# file whose tests vanish cannot pass silently.
set(python_test_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
  "SSLI_BIN=$<TARGET_FILE:ssli>"
  "SSLI_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "OMP_NUM_THREADS=1"
  "PYTHONDONTWRITEBYTECODE=1")
# Sanitizer build: the instrumented module needs the ASan runtime loaded
# first into the uninstrumented interpreter (top-level CMakeLists.txt).
if(SSLI_SANITIZE)
  list(APPEND python_test_env "LD_PRELOAD=${SSLI_ASAN_RUNTIME}")
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${python_tests})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -o console_output_style=classic
                   ${test_file})
  set_tests_properties(python.${name} PROPERTIES
    ENVIRONMENT "${python_test_env}" TIMEOUT 300 LABELS python)
endforeach()

# The example and the benchmark run once on the fixture so that they keep working.
set(example_out ${CMAKE_CURRENT_BINARY_DIR}/example)
add_test(NAME python.example_labels
         COMMAND ssli label --data=${PROJECT_SOURCE_DIR}/tests/data/sumo_fixture/val
                 --map=${PROJECT_SOURCE_DIR}/tests/data/sumo_fixture/maps --out=${example_out} --threads=2)
set_tests_properties(python.example_labels PROPERTIES FIXTURES_SETUP python_example_labels)
add_test(NAME python.example_train_toy_model
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/train_toy_model.py
                 --train=${example_out}/dataset.cache --val=${example_out}/dataset.cache --epochs=2)
set_tests_properties(python.example_train_toy_model PROPERTIES
  ENVIRONMENT "${python_test_env}" FIXTURES_REQUIRED python_example_labels
  PASS_REGULAR_EXPRESSION "epoch 1: mean loss.*minFDE_6 +[0-9.]+.*i_minFDE_6_all +[0-9.]+.*CAM_6 +[0-9.]+.*scenes +20")
add_test(NAME python.binding_bench_smoke
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_binding_bench.py
                 --ssli=$<TARGET_FILE:ssli> --repeat=1)
set_tests_properties(python.binding_bench_smoke PROPERTIES
  ENVIRONMENT "${python_test_env}"
  PASS_REGULAR_EXPRESSION "ssli.label.*ssli.metrics.*np.load")
