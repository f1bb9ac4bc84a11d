# libFuzzer targets for the readers of untrusted files (SSLI_SANITIZE builds
# only: clang, -fsanitize=fuzzer). Each target gets two ctest entries:
#   fuzz.<name>.corpus  every committed input of corpus/<name>/ once (the
#                       seeds and every crash or hang found so far);
#   fuzz.<name>.run     a fixed-time run (SSLI_FUZZ_SECONDS, default 30) from
#                       that corpus, new inputs going to a scratch directory.
set(SSLI_FUZZ_SECONDS 30 CACHE STRING "seconds per fuzz target in ctest")
# Coverage feedback for the fuzzed code only: io/ and the targets' own
# sources. The rest of the tree runs under ASan+UBSan without it (faster).
target_compile_options(ssli_io PRIVATE -fsanitize=fuzzer-no-link)
# name:reader source ("-": in ssli_io)[:extra corpus directory...]. The
# checkpoint and predictions readers need only io/, so their one source
# file is compiled in rather than their whole library. The real fixtures
# are seeds too.
set(data ${PROJECT_SOURCE_DIR}/tests/data)
set(fuzz_targets
  "csv_scene_fuzzer:-:${data}/argoverse_sample/data:${data}/sumo_fixture/val"
  "map_xml_fuzzer:-:${data}/sumo_fixture/maps"
  "cache_reader_fuzzer:-"
  "checkpoint_reader_fuzzer:solver/checkpoint.cc"
  "predictions_fuzzer:metrics/predictions_csv.cc")
foreach(entry ${fuzz_targets})
  string(REPLACE ":" ";" parts ${entry})
  list(POP_FRONT parts name reader)
  if(reader STREQUAL "-")
    add_executable(${name} ${name}.cc)
  else()
    add_executable(${name} ${name}.cc ${PROJECT_SOURCE_DIR}/${reader})
  endif()
  target_link_libraries(${name} PRIVATE ssli_io)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)
  # The static ASan runtime: libFuzzer's link order would not put the shared
  # one first, and no uninstrumented program loads these targets.
  target_link_options(${name} PRIVATE -fsanitize=fuzzer -static-libsan)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  list(JOIN parts "' '" extra)
  if(extra)
    set(extra "'${extra}'")
  endif()
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name})
  add_test(NAME fuzz.${name}.corpus COMMAND ${name} -runs=0 ${corpus} ${parts})
  # A crash or hang is written to scratch/<name>/crash-* (or timeout-*):
  # add it to corpus/<name>/ once fixed, so the corpus run keeps it fixed.
  add_test(NAME fuzz.${name}.run
           COMMAND sh -c "mkdir -p '${scratch}' && exec '$<TARGET_FILE:${name}>' \
               -max_total_time=${SSLI_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 \
               -max_len=262144 -seed=1 -print_final_stats=1 -artifact_prefix='${scratch}/' \
               '${scratch}' '${corpus}' ${extra}")
  set_tests_properties(fuzz.${name}.run PROPERTIES TIMEOUT 600)
endforeach()
