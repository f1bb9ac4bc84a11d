# `ssli ablate` with a run that fails: a pretext variant on a cache without
# interaction labels. The study exits 1 naming the failed run, the other run's
# result is written, and the progress counts only the steps runs really did
# ("4/8 steps", not the failed run's planned 4 as done) and the failure apart
# ("1/2 runs, 1 failed").
#
#   cmake -DSSLI=ssli -DSCENES=val_dir -DMAPS=maps_dir -DOUT=dir -P ablate_failed_run.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${SSLI}" cache "--data=${SCENES}" "--map=${MAPS}"
                        "--out=${OUT}/plain.cache" --threads=2 RESULT_VARIABLE rc OUTPUT_QUIET)
execute_process(COMMAND "${SSLI}" label "--data=${SCENES}" "--map=${MAPS}" "--out=${OUT}/int"
                        --select=interactive --threads=2 RESULT_VARIABLE rc2 OUTPUT_QUIET)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "cache/label of the fixture failed: ${rc} ${rc2}")
endif()
execute_process(
  COMMAND "${SSLI}" ablate "--train=${OUT}/plain.cache" "--val=${OUT}/int/dataset.cache"
          "--nonint=${OUT}/int/dataset.cache" "--out=${OUT}/study" --seeds=1 --max_steps=4
          --batch_size=2 --net_width=8 --val_points=2 --variants=baseline,dm --threads=1
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "a study with a failed run exited ${rc}, want 1:\n${err}")
endif()
foreach(expected "dm.seed1: worker exited with code 1" "has no interaction labels"
                 "4/8 steps" "1/2 runs, 1 failed")
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "stderr lacks '${expected}':\n${err}")
  endif()
endforeach()
if(NOT EXISTS "${OUT}/study/results/baseline.seed1.json" OR
   EXISTS "${OUT}/study/results/dm.seed1.json")
  message(FATAL_ERROR "want baseline's result and no dm result")
endif()
message("failed run counted apart")
