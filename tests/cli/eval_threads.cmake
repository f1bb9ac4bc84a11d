# `ssli eval --model` with --threads=1 must write the same
# predictions.csv (byte for byte) and metrics.json (apart from the "eval"
# run information, of which only the GEMM work must match) as the run with
# 2 threads in MODEL_OUT (both with batches of 3 scenes, so the 2 workers
# interleave 7 batches).
#
#   cmake -DSSLI=ssli -DMODEL=ckpt -DCACHE=dataset.cache -DMODEL_OUT=dir -DOUT=dir
#         -P eval_threads.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

eval_run("${SSLI}" eval "--model=${MODEL}" "--data=${CACHE}" "--out=${OUT}" --threads=1
         --eval_batch_size=3)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${MODEL_OUT}/predictions.csv"
                        "${OUT}/predictions.csv" RESULT_VARIABLE differ)
if(differ)
  message(FATAL_ERROR "predictions.csv differs between 1 and 2 threads")
endif()
eval_read_json(two "${MODEL_OUT}/metrics.json")
eval_read_json(one "${OUT}/metrics.json")
# The network's GEMM work is counted exactly: the same batches give the same
# count whatever the thread count, and a model run has some.
string(JSON gflop_two GET "${two}" eval network_gemm_gflop)
string(JSON gflop_one GET "${one}" eval network_gemm_gflop)
if(NOT gflop_one STREQUAL gflop_two OR NOT gflop_one GREATER 0)
  message(FATAL_ERROR "network_gemm_gflop: ${gflop_one} (1 thread) vs ${gflop_two} (2 threads)")
endif()
string(JSON two REMOVE "${two}" eval)
string(JSON one REMOVE "${one}" eval)
string(JSON same EQUAL "${two}" "${one}")
if(NOT same)
  message(FATAL_ERROR "metrics.json differs between 1 and 2 threads")
endif()
message("1 and 2 threads: identical outputs")
