# End-to-end checks of the `ssli` command on real files.
set(SAMPLE ${PROJECT_SOURCE_DIR}/tests/data/argoverse_sample/data)
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli.help COMMAND ssli help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "cache.*inspect.*render")

add_test(NAME cli.cache_help COMMAND ssli cache --help)
set_tests_properties(cli.cache_help PROPERTIES PASS_REGULAR_EXPRESSION "--data.*--frame.*--jobs")

add_test(NAME cli.unknown_command COMMAND ssli frobnicate)
set_tests_properties(cli.unknown_command PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.cache_real_sample
         COMMAND ssli cache --data=${SAMPLE} --out=${CLI_OUT}/sample.cache --jobs=2)
set_tests_properties(cli.cache_real_sample PROPERTIES
  PASS_REGULAR_EXPRESSION "scenes written +5"
  FIXTURES_SETUP sample_cache)

add_test(NAME cli.inspect_cached_scene COMMAND ssli inspect --cache=${CLI_OUT}/sample.cache --scene=3861)
set_tests_properties(cli.inspect_cached_scene PROPERTIES
  PASS_REGULAR_EXPRESSION "scene 3861 +city PIT"
  FIXTURES_REQUIRED sample_cache)

add_test(NAME cli.render_real_scene
         COMMAND ssli render --scene=${SAMPLE}/3700.csv --out=${CLI_OUT}/3700.svg)
set_tests_properties(cli.render_real_scene PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*3700.svg")

add_test(NAME cli.cache_missing_dir COMMAND ssli cache --data=/nonexistent --out=${CLI_OUT}/x.cache)
set_tests_properties(cli.cache_missing_dir PROPERTIES WILL_FAIL TRUE)
