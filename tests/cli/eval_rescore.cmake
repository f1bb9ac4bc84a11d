# `ssli eval --predictions` on the predictions.csv that `ssli eval --model`
# wrote must reproduce that run's metrics.json exactly (every value, every
# per-scene entry; only the "eval" run information differs).
#
#   cmake -DSSLI=ssli -DCACHE=dataset.cache -DMODEL_OUT=dir -DOUT=dir -P eval_rescore.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

eval_run("${SSLI}" eval "--predictions=${MODEL_OUT}/predictions.csv" "--data=${CACHE}"
         "--out=${OUT}" --threads=1)
eval_read_json(model "${MODEL_OUT}/metrics.json")
eval_read_json(rescored "${OUT}/metrics.json")
eval_check_keys("${model}")
string(JSON model REMOVE "${model}" eval)
string(JSON rescored REMOVE "${rescored}" eval)
string(JSON same EQUAL "${model}" "${rescored}")
if(NOT same)
  message(FATAL_ERROR "metrics.json of the rescored predictions differs from the model's")
endif()
string(JSON scenes GET "${model}" counts scenes)
message("rescored ${scenes} scenes: identical metrics")
