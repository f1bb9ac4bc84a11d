# ssli_library(NAME DEPS dep...): a static library made of every .cc in the
# calling folder (CONFIGURE_DEPENDS, so new files are picked up on rebuild),
# with the project root on the include path so headers read "io/scene.h".
# A folder without sources yet becomes an INTERFACE target with the same deps.
# Position-independent, so the Python module (python/) can link the same
# libraries; -fno-semantic-interposition keeps the calls inside a library
# as direct (and inlinable) as in a plain executable build.
function(ssli_library name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS})
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${name} PRIVATE -fno-semantic-interposition)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# ssli_test(NAME DEPS dep...): one GoogleTest executable from every .cc in the
# calling tests/ subfolder, registered with ctest test by test.
function(ssli_test name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SSLI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SSLI_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# ssli_test_avx2_path(NAME): runs the test executable NAME once more, whole,
# on the AVX2 path -- the nets kernels and oneDNN capped at AVX2
# (nets/kernels/kernels.h), as on an AVX2-only node. For the tests that run
# the network's kernels.
function(ssli_test_avx2_path name)
  add_test(NAME ${name}.avx2_path COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name}.avx2_path PROPERTIES TIMEOUT 600
    ENVIRONMENT "SSLI_MAX_CPU_ISA=AVX2;ONEDNN_MAX_CPU_ISA=AVX2")
endfunction()
