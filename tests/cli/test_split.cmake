# The observation-only test split (Argoverse v1 test CSVs: 20 timestamps, no
# future): the real sample scenes cut to their first 20 timestamps go through
# `ssli cache` (marked observation-only) and `ssli eval --model --h5`, which
# writes the leaderboard file and scores nothing. The model sees only the
# observed part of a scene (SPEC §1), so its forecasts for the cut scenes
# must equal those for the full scenes: predictions.csv and the HDF5 file
# byte for byte.
#
#   cmake -DSSLI=ssli -DMODEL=ckpt -DFULL=dir -DCUT=dir -DOUT=dir -P test_split.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
eval_run("${SSLI}" cache "--data=${FULL}" "--out=${OUT}/full.cache" --threads=2)
execute_process(COMMAND "${SSLI}" cache "--data=${CUT}" "--out=${OUT}/cut.cache" --threads=2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "scenes written +5" OR
   NOT out MATCHES "observation-only scenes +5")
  message(FATAL_ERROR "cache of the cut scenes: expected 5 observation-only scenes written\n${err}")
endif()

eval_run("${SSLI}" eval "--model=${MODEL}" "--data=${OUT}/full.cache" "--out=${OUT}/eval_full"
         --threads=1 --h5)
execute_process(COMMAND "${SSLI}" eval "--model=${MODEL}" "--data=${OUT}/cut.cache"
                        "--out=${OUT}/eval_cut" --threads=1 --h5
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "eval of the observation-only cache failed (${rc})\n${err}")
endif()
if(NOT out MATCHES "5 observation-only scene\\(s\\) predicted but not scored: no future")
  message(FATAL_ERROR "eval did not say that the metrics were skipped")
endif()
if(NOT out MATCHES "wrote [^\n]*argoverse_forecasting.h5")
  message(FATAL_ERROR "eval of the observation-only cache wrote no HDF5 file")
endif()

eval_read_json(cut "${OUT}/eval_cut/metrics.json")
eval_expect("${cut}" 5 eval observation_only_scenes)
eval_expect("${cut}" 0 eval scenes_skipped)
eval_expect("${cut}" 0 counts scenes)
eval_read_json(full "${OUT}/eval_full/metrics.json")
eval_expect("${full}" 0 eval observation_only_scenes)
eval_expect("${full}" 5 counts scenes)

foreach(file predictions.csv argoverse_forecasting.h5)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/eval_full/${file}"
                          "${OUT}/eval_cut/${file}" RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "${file} differs between the full and the observation-only scenes")
  endif()
endforeach()
message("test split of 5 scenes: forecasts identical to the full scenes")
