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

# label -> train (a few steps) -> report on the real samples (SPEC §5, §6).
add_test(NAME cli.train_help COMMAND ssli train --help)
set_tests_properties(cli.train_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--batch_size.*--pretext.*--resume.*--train.*--variant")

add_test(NAME cli.train_label_samples
         COMMAND ssli label --data=${SAMPLE} --out=${CLI_OUT}/train_labels --jobs=2)
set_tests_properties(cli.train_label_samples PROPERTIES
  PASS_REGULAR_EXPRESSION "labeled dataset cache"
  FIXTURES_SETUP train_labels)

add_test(NAME cli.train_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${CLI_OUT}/train_run)
set_tests_properties(cli.train_clean PROPERTIES FIXTURES_SETUP train_clean)

add_test(NAME cli.train_few_steps
         COMMAND ssli train --train=${CLI_OUT}/train_labels/dataset.cache
                 --val=${CLI_OUT}/train_labels/dataset.cache --out=${CLI_OUT}/train_run
                 --variant=baseline --pretext=all --epochs=2 --batch_size=2 --max_steps=3
                 --seed=1 --threads=1 --net_width=32)
set_tests_properties(cli.train_few_steps PROPERTIES
  PASS_REGULAR_EXPRESSION "epoch 0 done.*val minFDE_6.*COMPLETED, 3 iterations.*validation +minFDE_6"
  FIXTURES_REQUIRED "train_labels;train_clean"
  FIXTURES_SETUP train_run)

add_test(NAME cli.train_report COMMAND ssli report ${CLI_OUT}/train_run)
set_tests_properties(cli.train_report PROPERTIES
  PASS_REGULAR_EXPRESSION "COMPLETED.*Cost per epoch.*range_gap.*confined to A2A.*backward.*scenes/s.*loss_curves.svg"
  FIXTURES_REQUIRED train_run)

add_test(NAME cli.train_existing_run_refused
         COMMAND ssli train --train=${CLI_OUT}/train_labels/dataset.cache --out=${CLI_OUT}/train_run
                 --pretext=all --net_width=32)
set_tests_properties(cli.train_existing_run_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "already holds a run"
  FIXTURES_REQUIRED train_run)

add_test(NAME cli.train_missing_cache
         COMMAND ssli train --train=${CLI_OUT}/no_such.cache --out=${CLI_OUT}/train_missing)
set_tests_properties(cli.train_missing_cache PROPERTIES WILL_FAIL TRUE)

# ssli eval (SPEC §7) on the SUMO fixture: label -> a tiny 2-step network ->
# eval --model (tables, predictions.csv, metrics.json, HDF5) -> eval
# --predictions of that file (identical metrics) and of perfect target-only
# predictions (minFDE ~ 0, every scene scored).
set(SUMO_FIXTURE ${PROJECT_SOURCE_DIR}/tests/data/sumo_fixture)
set(EVAL_CACHE ${CLI_OUT}/eval_labels/dataset.cache)

add_test(NAME cli.eval_help COMMAND ssli eval --help)
set_tests_properties(cli.eval_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--data.*--eval_threads.*--h5.*--model.*--out.*--predictions")

add_test(NAME cli.eval_label_fixture
         COMMAND ssli label --data=${SUMO_FIXTURE}/val --map=${SUMO_FIXTURE}/maps
                 --out=${CLI_OUT}/eval_labels --jobs=2)
set_tests_properties(cli.eval_label_fixture PROPERTIES
  PASS_REGULAR_EXPRESSION "labeled dataset cache"
  FIXTURES_SETUP eval_labels)

add_test(NAME cli.eval_needs_one_source
         COMMAND ssli eval --data=${EVAL_CACHE} --out=${CLI_OUT}/eval_none)
set_tests_properties(cli.eval_needs_one_source PROPERTIES
  PASS_REGULAR_EXPRESSION "give exactly one of --model and --predictions")

add_test(NAME cli.eval_missing_predictions_file
         COMMAND ssli eval --predictions=${CLI_OUT}/no_such.csv --data=${EVAL_CACHE}
                 --out=${CLI_OUT}/eval_none)
set_tests_properties(cli.eval_missing_predictions_file PROPERTIES WILL_FAIL TRUE
  FIXTURES_REQUIRED eval_labels)

add_test(NAME cli.eval_perfect_targets
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DSCENES=${SUMO_FIXTURE}/val
                 -DCACHE=${EVAL_CACHE} -DOUT=${CLI_OUT}/eval_perfect
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_perfect_targets.cmake)
set_tests_properties(cli.eval_perfect_targets PROPERTIES
  PASS_REGULAR_EXPRESSION "perfect target predictions of 20 scenes: OK"
  FIXTURES_REQUIRED eval_labels)

add_test(NAME cli.eval_net_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${CLI_OUT}/eval_net)
set_tests_properties(cli.eval_net_clean PROPERTIES FIXTURES_SETUP eval_net_clean)

add_test(NAME cli.eval_train_tiny_net
         COMMAND ssli train --train=${EVAL_CACHE} --out=${CLI_OUT}/eval_net --epochs=1
                 --batch_size=4 --max_steps=2 --val_every=0 --net_width=16 --threads=1 --seed=1)
set_tests_properties(cli.eval_train_tiny_net PROPERTIES
  PASS_REGULAR_EXPRESSION "COMPLETED"
  FIXTURES_REQUIRED "eval_labels;eval_net_clean"
  FIXTURES_SETUP eval_net)

add_test(NAME cli.eval_model
         COMMAND ssli eval --model=${CLI_OUT}/eval_net/last.ckpt --data=${EVAL_CACHE}
                 --out=${CLI_OUT}/eval_model --eval_threads=2 --eval_batch_size=3 --h5)
set_tests_properties(cli.eval_model PROPERTIES
  PASS_REGULAR_EXPRESSION "Table I.*Table II.*Per agent class.*car.*evaluated 20 of 20 cached scenes.*wrote [^\n]*predictions.csv.*wrote [^\n]*metrics.json.*wrote [^\n]*argoverse_forecasting.h5"
  FIXTURES_REQUIRED "eval_labels;eval_net"
  FIXTURES_SETUP eval_model)

add_test(NAME cli.eval_rescore_model_predictions
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DCACHE=${EVAL_CACHE}
                 -DMODEL_OUT=${CLI_OUT}/eval_model -DOUT=${CLI_OUT}/eval_rescored
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_rescore.cmake)
set_tests_properties(cli.eval_rescore_model_predictions PROPERTIES
  PASS_REGULAR_EXPRESSION "rescored 20 scenes: identical metrics"
  FIXTURES_REQUIRED "eval_labels;eval_model")

add_test(NAME cli.eval_model_thread_count_invariant
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DMODEL=${CLI_OUT}/eval_net/last.ckpt
                 -DCACHE=${EVAL_CACHE} -DMODEL_OUT=${CLI_OUT}/eval_model
                 -DOUT=${CLI_OUT}/eval_model_1thread -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_threads.cmake)
set_tests_properties(cli.eval_model_thread_count_invariant PROPERTIES
  PASS_REGULAR_EXPRESSION "1 and 2 threads: identical outputs"
  FIXTURES_REQUIRED "eval_labels;eval_net;eval_model")

# `ssli ablate` (SPEC §8): a tiny study on the SUMO fixture, resumed once.
add_test(NAME cli.ablate_study
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DSCENES=${SUMO_FIXTURE}/val
                 -DMAPS=${SUMO_FIXTURE}/maps -DOUT=${CLI_OUT}/ablate
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/ablate_study.cmake)

# The observation-only test split (real scenes cut to 20 timestamps): cache,
# eval --model --h5 with every metric skipped, forecasts equal to the full
# scenes'.
add_test(NAME cli.test_split_leaderboard_file
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DMODEL=${CLI_OUT}/train_run/last.ckpt
                 -DFULL=${SAMPLE} -DCUT=${PROJECT_SOURCE_DIR}/tests/data/argoverse_test_split/data
                 -DOUT=${CLI_OUT}/test_split -P ${CMAKE_CURRENT_SOURCE_DIR}/test_split.cmake)
set_tests_properties(cli.test_split_leaderboard_file PROPERTIES
  PASS_REGULAR_EXPRESSION "test split of 5 scenes: forecasts identical to the full scenes"
  FIXTURES_REQUIRED train_run)

# The real Argoverse 2 scenario through inspect, render, cache, label, train
# and eval; a bad .parquet's error.
add_test(NAME cli.av2_scenario_pipeline
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DAV2=${PROJECT_SOURCE_DIR}/tests/data/av2
                 -DOUT=${CLI_OUT}/av2 -P ${CMAKE_CURRENT_SOURCE_DIR}/av2_pipeline.cmake)
set_tests_properties(cli.av2_scenario_pipeline PROPERTIES
  PASS_REGULAR_EXPRESSION "AV2 scenario: inspect, render, cache, label, train, eval OK")

# The AVX2 path (kernels and oneDNN capped at AVX2) and bf16 products give
# the metrics of the default run within float tolerance (nets/kernels/kernels.h).
add_test(NAME cli.eval_isa_and_precision
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DMODEL=${CLI_OUT}/eval_net/last.ckpt
                 -DCACHE=${EVAL_CACHE} -DMODEL_OUT=${CLI_OUT}/eval_model
                 -DOUT=${CLI_OUT}/eval_isa -P ${CMAKE_CURRENT_SOURCE_DIR}/eval_isa_precision.cmake)
set_tests_properties(cli.eval_isa_and_precision PROPERTIES
  PASS_REGULAR_EXPRESSION "AVX2 path.*metrics agree"
  FIXTURES_REQUIRED "eval_labels;eval_net;eval_model")

# Fault injection (docs/reliability.md): kill -9 at seeded random points and
# a full disk (a small tmpfs, root only) for each subcommand that writes.
find_program(SSLI_PYTHON3 NAMES python3 REQUIRED)
# generate: 3 kills (each rerun is a SUMO simulation).
foreach(command cache label train eval render generate audit report ablate)
  set(kills 6)
  if(command STREQUAL "generate")
    set(kills 3)
  endif()
  add_test(NAME cli.fault_injection.${command}
           COMMAND ${SSLI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.py
                   --ssli=$<TARGET_FILE:ssli> --command=${command}
                   --work=${CLI_OUT}/fault_${command} --kills=${kills} --seed=1)
  set_tests_properties(cli.fault_injection.${command} PROPERTIES
    PASS_REGULAR_EXPRESSION "${command}: kill -9 x${kills} and ENOSPC"
    TIMEOUT 900)
endforeach()

# Reliability of `ssli train` runs (docs/reliability.md).
set(TRAIN_FEW_STEPS_FLAGS "--train=${CLI_OUT}/train_labels/dataset.cache \
    --val=${CLI_OUT}/train_labels/dataset.cache --out=${CLI_OUT}/train_run --variant=baseline \
    --pretext=all --epochs=2 --batch_size=2 --max_steps=3 --seed=1 --threads=1 --net_width=32")
add_test(NAME cli.train_resume_of_complete_run_changes_nothing
         COMMAND sh -c "before=$(cat '${CLI_OUT}/train_run/run_summary.json' | cksum) && \
             '$<TARGET_FILE:ssli>' train ${TRAIN_FEW_STEPS_FLAGS} --resume && \
             test \"$before\" = \"$(cat '${CLI_OUT}/train_run/run_summary.json' | cksum)\" && \
             echo summary unchanged")
set_tests_properties(cli.train_resume_of_complete_run_changes_nothing PROPERTIES
  PASS_REGULAR_EXPRESSION "is complete \\(3 steps\\): nothing to do, nothing changed.*summary unchanged"
  FIXTURES_REQUIRED train_run)

# The same number of scenes (5), other scenes: the content digest tells them apart.
add_test(NAME cli.train_resume_with_other_cache_refused
         COMMAND sh -c "rm -rf '${CLI_OUT}/other5' && mkdir -p '${CLI_OUT}/other5' && \
             for s in 1 2 3 4 5; do cp '${SUMO_FIXTURE}/val/'$s.* '${CLI_OUT}/other5/'; done && \
             '$<TARGET_FILE:ssli>' label --data='${CLI_OUT}/other5' --map='${SUMO_FIXTURE}/maps' \
                 --out='${CLI_OUT}/other5_labels' --jobs=1 >/dev/null && \
             '$<TARGET_FILE:ssli>' train ${TRAIN_FEW_STEPS_FLAGS} --max_steps=4 --resume \
                 --train='${CLI_OUT}/other5_labels/dataset.cache'")
set_tests_properties(cli.train_resume_with_other_cache_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "--resume with another training cache"
  FIXTURES_REQUIRED train_run)

add_test(NAME cli.train_into_nonempty_dir_refused
         COMMAND sh -c "rm -rf '${CLI_OUT}/nonempty' && mkdir -p '${CLI_OUT}/nonempty' && \
             touch '${CLI_OUT}/nonempty/notes.txt' && \
             '$<TARGET_FILE:ssli>' train --train='${CLI_OUT}/train_labels/dataset.cache' \
                 --out='${CLI_OUT}/nonempty' --max_steps=1 --net_width=16; \
             test $? -eq 1 && test ! -e '${CLI_OUT}/nonempty/options.json' && echo refused")
set_tests_properties(cli.train_into_nonempty_dir_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "nonempty: not empty \\(notes.txt\\).*--overwrite.*refused"
  FIXTURES_REQUIRED train_labels)

# One exit-status rule: 0 success, 1 the run failed, 2 usage.
add_test(NAME cli.exit_status_rule
         COMMAND sh -c "s=$<TARGET_FILE:ssli>; \
             $s >/dev/null 2>&1; a=$?; $s cache --bogus=1 >/dev/null 2>&1; b=$?; \
             $s cache --jobs=abc >/dev/null 2>&1; c=$?; $s cache >/dev/null 2>&1; d=$?; \
             $s frobnicate >/dev/null 2>&1; e=$?; \
             $s cache --data=/nonexistent --out=${CLI_OUT}/x.cache >/dev/null 2>&1; f=$?; \
             $s help >/dev/null 2>&1; g=$?; echo \"statuses $a $b $c $d $e $f $g\"")
set_tests_properties(cli.exit_status_rule PROPERTIES
  PASS_REGULAR_EXPRESSION "statuses 2 2 2 2 2 1 0")

add_test(NAME cli.cache_bad_summary_path_fails_before_building
         COMMAND sh -c "rm -f '${CLI_OUT}/early.cache' && '$<TARGET_FILE:ssli>' cache \
             --data=${SAMPLE} --out='${CLI_OUT}/early.cache' --summary_json=/nonexistent/s.json; \
             test $? -eq 1 && test ! -e '${CLI_OUT}/early.cache' && echo nothing built")
set_tests_properties(cli.cache_bad_summary_path_fails_before_building PROPERTIES
  PASS_REGULAR_EXPRESSION "/nonexistent/s.json: directory /nonexistent does not exist.*nothing built")

add_test(NAME cli.label_failure_leaves_no_empty_dir
         COMMAND sh -c "rm -rf '${CLI_OUT}/label_bad' '${CLI_OUT}/label_bad_out' && \
             mkdir -p '${CLI_OUT}/label_bad' && echo 'not,a,scene' > '${CLI_OUT}/label_bad/x.csv' && \
             '$<TARGET_FILE:ssli>' label --data='${CLI_OUT}/label_bad' --out='${CLI_OUT}/label_bad_out'; \
             test $? -eq 1 && test ! -e '${CLI_OUT}/label_bad_out' && echo no directory left")
set_tests_properties(cli.label_failure_leaves_no_empty_dir PROPERTIES
  PASS_REGULAR_EXPRESSION "all 1 scenes were skipped.*no directory left")
