# End-to-end checks of the `ssli` command on real files.
set(SAMPLE ${PROJECT_SOURCE_DIR}/tests/data/argoverse_sample/data)
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli.help COMMAND ssli help)
set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "cache.*inspect.*render")

add_test(NAME cli.cache_help COMMAND ssli cache --help)
set_tests_properties(cli.cache_help PROPERTIES PASS_REGULAR_EXPRESSION "--data.*--frame.*--threads")

add_test(NAME cli.unknown_command COMMAND ssli frobnicate)
set_tests_properties(cli.unknown_command PROPERTIES WILL_FAIL TRUE)

add_test(NAME cli.cache_real_sample
         COMMAND ssli cache --data=${SAMPLE} --out=${CLI_OUT}/sample.cache --threads=2)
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
         COMMAND ssli label --data=${SAMPLE} --out=${CLI_OUT}/train_labels --threads=2)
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
  PASS_REGULAR_EXPRESSION "--data.*--h5.*--model.*--out.*--predictions.*--threads")

add_test(NAME cli.eval_label_fixture
         COMMAND ssli label --data=${SUMO_FIXTURE}/val --map=${SUMO_FIXTURE}/maps
                 --out=${CLI_OUT}/eval_labels --threads=2)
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
                 --out=${CLI_OUT}/eval_model --threads=2 --eval_batch_size=3 --h5)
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
add_test(NAME cli.ablate_failed_run_counted
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DSCENES=${SUMO_FIXTURE}/val
                 -DMAPS=${SUMO_FIXTURE}/maps -DOUT=${CLI_OUT}/ablate_failed
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/ablate_failed_run.cmake)
set_tests_properties(cli.ablate_failed_run_counted PROPERTIES
  PASS_REGULAR_EXPRESSION "failed run counted apart")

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
                 -DAV1=${PROJECT_SOURCE_DIR}/tests/data/argoverse_sample/data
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
                 --out='${CLI_OUT}/other5_labels' --threads=1 >/dev/null && \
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
             $s cache --threads=abc >/dev/null 2>&1; c=$?; $s cache >/dev/null 2>&1; d=$?; \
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

# Command-line hygiene (README command table, bin/command_flags.h): a flag of
# another command is a usage error naming it; --help lists only the command's
# own flags; old flag names are deprecated aliases; --version.
add_test(NAME cli.flag_of_other_command_refused
         COMMAND sh -c "'$<TARGET_FILE:ssli>' inspect --scene=${SAMPLE}/3700.csv --solver=lbfgs \
             --epochs=3; echo \"status $?\"")
set_tests_properties(cli.flag_of_other_command_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "ssli inspect: --solver is not a flag of this command.*status 2")

add_test(NAME cli.help_lists_only_own_flags COMMAND ssli inspect --help)
set_tests_properties(cli.help_lists_only_own_flags PROPERTIES
  PASS_REGULAR_EXPRESSION "usage: ssli inspect.*--cache.*--frame.*--map.*--scene"
  FAIL_REGULAR_EXPRESSION "--epochs|--solver|--threads|--out ")

add_test(NAME cli.deprecated_flag_is_an_alias
         COMMAND sh -c "'$<TARGET_FILE:ssli>' eval --eval_threads=1 --data=x.cache --out=x; \
             echo \"status $?\"; '$<TARGET_FILE:ssli>' inspect --jobs=2; echo \"status $?\"")
set_tests_properties(cli.deprecated_flag_is_an_alias PROPERTIES
  PASS_REGULAR_EXPRESSION "--eval_threads is deprecated: use --threads.*give exactly one of --model and --predictions.*status 2.*unknown flag '--jobs=2'.*status 2")

add_test(NAME cli.version COMMAND ssli --version)
set_tests_properties(cli.version PROPERTIES
  PASS_REGULAR_EXPRESSION "ssli [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]+(-dirty)?, [A-Za-z]+ build\\)\nkernels x86-64-v[34].*oneDNN [0-9.]+ ")

add_test(NAME cli.help_texts_name_what_is_read
         COMMAND sh -c "s='$<TARGET_FILE:ssli>'; $s report --help; $s eval --help; $s render --help")
set_tests_properties(cli.help_texts_name_what_is_read PROPERTIES
  PASS_REGULAR_EXPRESSION "usage: ssli report RUN_DIR.*--data \\(string[^\n]*\n +the dataset cache.*--scene \\(string[^\n]*\n +the scene to draw: an Argoverse v1 \\.csv or an Argoverse 2")

add_test(NAME cli.render_unknown_highlight_refused
         COMMAND sh -c "rm -f '${CLI_OUT}/hl.svg'; '$<TARGET_FILE:ssli>' render --scene=${SAMPLE}/3700.csv \
             --highlight=no-such-track --out='${CLI_OUT}/hl.svg'; \
             echo \"status $?\"; test ! -e '${CLI_OUT}/hl.svg' && echo nothing written")
set_tests_properties(cli.render_unknown_highlight_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "--highlight: no track 'no-such-track' in .*status 2.*nothing written")

# --frame on a CSV is honoured (the paper frame's heading is the raw
# p19 - p18, the robust one a smoothed heading: they differ on real data);
# on a cache record it is refused.
add_test(NAME cli.inspect_frame_honoured_or_refused
         COMMAND sh -c "s='$<TARGET_FILE:ssli>'; \
             a=$($s inspect --scene=${SAMPLE}/3700.csv --frame=robust | grep heading); \
             b=$($s inspect --scene=${SAMPLE}/3700.csv --frame=paper | grep heading); \
             test -n \"$a\" && test \"$a\" != \"$b\" && echo \"frames differ: $a / $b\"; \
             $s inspect --cache=${CLI_OUT}/sample.cache --scene=3861 --frame=paper; echo \"status $?\"")
set_tests_properties(cli.inspect_frame_honoured_or_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "frames differ: .*--frame applies to a scene file.*status 2"
  FIXTURES_REQUIRED sample_cache)

# A binary file given as a CSV: the error quotes it escaped, never raw bytes.
add_test(NAME cli.binary_input_never_echoed
         COMMAND sh -c "cp '${PROJECT_SOURCE_DIR}/tests/data/av2/forecasting_scenarios/0a1e6f0a-1817-4a98-b02e-db8c9327d151/scenario_0a1e6f0a-1817-4a98-b02e-db8c9327d151.parquet' '${CLI_OUT}/binary.csv' && \
             '$<TARGET_FILE:ssli>' inspect --scene='${CLI_OUT}/binary.csv' > '${CLI_OUT}/binary.err' 2>&1; \
             echo \"status $?\"; LC_ALL=C grep -c '[^[:print:][:space:]]' '${CLI_OUT}/binary.err'; \
             head -c 300 '${CLI_OUT}/binary.err'")
set_tests_properties(cli.binary_input_never_echoed PROPERTIES
  PASS_REGULAR_EXPRESSION "status 1\n0\n.*binary.csv")

add_test(NAME cli.cache_all_skipped_writes_nothing
         COMMAND sh -c "rm -rf '${CLI_OUT}/cache_bad' '${CLI_OUT}/cache_bad.cache' && \
             mkdir -p '${CLI_OUT}/cache_bad' && echo 'not,a,scene' > '${CLI_OUT}/cache_bad/x.csv' && \
             '$<TARGET_FILE:ssli>' cache --data='${CLI_OUT}/cache_bad' --out='${CLI_OUT}/cache_bad.cache'; \
             echo \"status $?\"; test ! -e '${CLI_OUT}/cache_bad.cache' && echo no cache left")
set_tests_properties(cli.cache_all_skipped_writes_nothing PROPERTIES
  PASS_REGULAR_EXPRESSION "all 1 scenes were skipped.*status 1.*no cache left")

# Pretext tasks need interaction labels: refused on an unlabeled cache.
add_test(NAME cli.train_pretext_on_unlabeled_cache_refused
         COMMAND sh -c "'$<TARGET_FILE:ssli>' train --train=${CLI_OUT}/sample.cache \
             --out='${CLI_OUT}/pretext_unlabeled' --pretext=dm --net_width=16 --max_steps=1; \
             echo \"status $?\"; test ! -e '${CLI_OUT}/pretext_unlabeled/last.ckpt' && echo no run")
set_tests_properties(cli.train_pretext_on_unlabeled_cache_refused PROPERTIES
  PASS_REGULAR_EXPRESSION "interaction labels.*status 1.*no run"
  FIXTURES_REQUIRED sample_cache)

# The default shard count does not depend on the thread count (docs/cluster.md).
add_test(NAME cli.train_default_shards_thread_count_invariant
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DCACHE=${CLI_OUT}/train_labels/dataset.cache
                 -DOUT=${CLI_OUT}/train_threads -P ${CMAKE_CURRENT_SOURCE_DIR}/train_threads.cmake)
set_tests_properties(cli.train_default_shards_thread_count_invariant PROPERTIES
  PASS_REGULAR_EXPRESSION "1 and 2 threads, default shards: identical predictions"
  FIXTURES_REQUIRED train_labels)

# Solver edge cases (docs/reliability.md): LBFGS step count and resume;
# best.ckpt after a stopped and resumed run.
add_test(NAME cli.train_lbfgs_exact_steps_and_resume
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DCACHE=${CLI_OUT}/train_labels/dataset.cache
                 -DOUT=${CLI_OUT}/lbfgs_steps -P ${CMAKE_CURRENT_SOURCE_DIR}/lbfgs_steps.cmake)
set_tests_properties(cli.train_lbfgs_exact_steps_and_resume PROPERTIES
  PASS_REGULAR_EXPRESSION "lbfgs: 3 steps, resumed 3 more"
  FIXTURES_REQUIRED train_labels)
add_test(NAME cli.train_stopped_and_resumed_outputs_identical
         COMMAND ${CMAKE_COMMAND} -DSSLI=$<TARGET_FILE:ssli> -DCACHE=${CLI_OUT}/train_labels/dataset.cache
                 -DVAL=${EVAL_CACHE} -DOUT=${CLI_OUT}/resume_outputs
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/train_resume_outputs.cmake)
set_tests_properties(cli.train_stopped_and_resumed_outputs_identical PROPERTIES
  PASS_REGULAR_EXPRESSION "best.ckpt and last.ckpt identical to the uninterrupted run"
  FIXTURES_REQUIRED "train_labels;eval_labels")

# report.html of `ssli audit` and `ssli eval --report` in headless Chromium
# (metrics/html_report.h, docs/reports.md): tables, inline pictures, no
# outside request, sorting; a screenshot beside each report.
find_program(SSLI_NODE NAMES node nodejs)
find_program(SSLI_CHROMIUM NAMES chromium chromium-browser)
set(REPORT_TEST ${PROJECT_SOURCE_DIR}/tests/report/report_browser_test.mjs)
add_test(NAME cli.audit_report_html
         COMMAND sh -c "rm -rf '${CLI_OUT}/audit' && '$<TARGET_FILE:ssli>' audit \
             --predictions='${CLI_OUT}/eval_model/predictions.csv' --data='${SUMO_FIXTURE}/val' \
             --map='${SUMO_FIXTURE}/maps' --out='${CLI_OUT}/audit' --audit_worst=3 && \
             grep -q 'near-collision' '${CLI_OUT}/audit/summary.txt' && \
             '${SSLI_NODE}' '${REPORT_TEST}' --chromium='${SSLI_CHROMIUM}' \
             --report='${CLI_OUT}/audit/report.html' --screenshot='${CLI_OUT}/audit/report.png' \
             --min_pictures=1 --events")
set_tests_properties(cli.audit_report_html PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote [^\n]*report.html.*report.html in Chromium: OK"
  FIXTURES_REQUIRED eval_model TIMEOUT 300)
add_test(NAME cli.eval_report_html
         COMMAND sh -c "rm -rf '${CLI_OUT}/eval_report' && '$<TARGET_FILE:ssli>' eval \
             --predictions='${CLI_OUT}/eval_model/predictions.csv' --data='${EVAL_CACHE}' \
             --out='${CLI_OUT}/eval_report' --report --threads=1 && \
             '${SSLI_NODE}' '${REPORT_TEST}' --chromium='${SSLI_CHROMIUM}' \
             --report='${CLI_OUT}/eval_report/report.html' \
             --screenshot='${CLI_OUT}/eval_report/report.png'")
set_tests_properties(cli.eval_report_html PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote [^\n]*report.html.*report.html in Chromium: OK"
  FIXTURES_REQUIRED "eval_labels;eval_model" TIMEOUT 300)

# The picture and table of the committed held-target curve (scripts/interaction_curve's records).
add_test(NAME cli.curve_of_committed_records
         COMMAND sh -c "'$<TARGET_FILE:ssli>' curve \
             --data='${PROJECT_SOURCE_DIR}/results/interaction_curve_held12_lt2' \
             --out='${CLI_OUT}/curve.svg' && echo polylines $(grep -o '<polyline' '${CLI_OUT}/curve.svg' | wc -l); \
             rm -rf '${CLI_OUT}/curve_empty' && mkdir -p '${CLI_OUT}/curve_empty' && \
             '$<TARGET_FILE:ssli>' curve --data='${CLI_OUT}/curve_empty' >/dev/null 2>&1; \
             echo empty status $?")
set_tests_properties(cli.curve_of_committed_records PROPERTIES
  PASS_REGULAR_EXPRESSION "\\| 128000 \\| 1.104 \\|.*polylines [2-9].*empty status 1")
