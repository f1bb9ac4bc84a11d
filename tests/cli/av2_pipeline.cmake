# The real Argoverse 2 scenario (tests/data/av2) through every command:
# inspect, render, cache, label, train (a few steps), eval --model; and a
# bad .parquet gets a clear, printable error from inspect and is skipped
# and counted by cache.
#
#   cmake -DSSLI=ssli -DAV2=dir -DOUT=dir -P av2_pipeline.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

set(ID 0a1e6f0a-1817-4a98-b02e-db8c9327d151)
set(PARQUET ${AV2}/forecasting_scenarios/${ID}/scenario_${ID}.parquet)
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

# Runs the command and fails unless it exits with 0 and prints `pattern`.
function(expect_output pattern)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0 OR NOT out MATCHES "${pattern}")
    message(FATAL_ERROR "expected exit 0 and '${pattern}' from: ${ARGN}\n${err}")
  endif()
endfunction()

expect_output("41 tracks \\(25 observed at step 19\\).*map: 71 lanes.*city austin.*target 138951"
              "${SSLI}" inspect "--scene=${PARQUET}")
expect_output("wrote [^\n]*av2.svg" "${SSLI}" render "--scene=${PARQUET}" "--out=${OUT}/av2.svg")
file(READ "${OUT}/av2.svg" svg)
if(NOT svg MATCHES "<svg" OR NOT svg MATCHES "<polyline")
  message(FATAL_ERROR "av2.svg has no drawing")
endif()
expect_output("scenes written +1" "${SSLI}" cache "--data=${AV2}/forecasting_scenarios"
              "--out=${OUT}/av2.cache" --threads=1)
expect_output("labeled dataset cache" "${SSLI}" label "--data=${AV2}/forecasting_scenarios"
              "--out=${OUT}/labels" --threads=1)
expect_output("COMPLETED" "${SSLI}" train "--train=${OUT}/labels/dataset.cache"
              "--out=${OUT}/run" --epochs=1 --batch_size=1 --max_steps=2 --val_every=0
              --net_width=16 --threads=1 --seed=1)
expect_output("evaluated 1 of 1 cached scenes" "${SSLI}" eval "--model=${OUT}/run/last.ckpt"
              "--data=${OUT}/labels/dataset.cache" "--out=${OUT}/eval" --threads=1)
eval_read_json(metrics "${OUT}/eval/metrics.json")
eval_check_keys("${metrics}")
eval_expect("${metrics}" 1 counts scenes)

# A bad .parquet: a clear message naming the file, no raw bytes.
file(MAKE_DIRECTORY "${OUT}/bad/x")
string(ASCII 1 2 raw)
file(WRITE "${OUT}/bad/x/scenario_x.parquet" "PAR1${raw}garbage")
execute_process(COMMAND "${SSLI}" inspect "--scene=${OUT}/bad/x/scenario_x.parquet"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "scenario_x.parquet: not a Parquet file")
  message(FATAL_ERROR "bad parquet: expected a failure naming the file, got (${rc}) ${err}")
endif()
if(err MATCHES "[${raw}]")
  message(FATAL_ERROR "the message prints raw bytes of the file: ${err}")
endif()
file(COPY "${AV2}/forecasting_scenarios/${ID}" DESTINATION "${OUT}/bad")
expect_output("scenes written +1.*bad_av2_scenario +1.*skipped: [^\n]*scenario_x.parquet: not a Parquet file"
              "${SSLI}" cache "--data=${OUT}/bad" "--out=${OUT}/bad.cache")
message("AV2 scenario: inspect, render, cache, label, train, eval OK")
