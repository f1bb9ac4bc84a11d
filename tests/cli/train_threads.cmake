# `ssli train` with the default shard count (nets::DefaultShardCount: about
# 4 scenes a shard, a multiple of the threads) gives the same parameters on
# 1 and 2 threads: a batch of 5 is 2 shards either way, and the models'
# predictions.csv (ssli eval on one thread) are byte-identical.
#   cmake -DSSLI=ssli -DCACHE=labeled.cache -DOUT=dir -P train_threads.cmake
file(REMOVE_RECURSE ${OUT})
function(run)
  execute_process(COMMAND "${SSLI}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ssli ${ARGN}: exit ${rc}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
foreach(threads 1 2)
  run(train "--train=${CACHE}" "--out=${OUT}/run${threads}" --variant=baseline --pretext=all
      --epochs=2 --batch_size=5 --seed=4 --net_width=16 --val_every=0 --threads=${threads})
  if(NOT out MATCHES "x ${threads} threads?, 2 shards per batch")
    message(FATAL_ERROR "--threads=${threads}: not 2 shards per batch\n${out}")
  endif()
  run(eval "--model=${OUT}/run${threads}/last.ckpt" "--data=${CACHE}" "--out=${OUT}/eval${threads}"
      --threads=1)
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/eval1/predictions.csv
                        ${OUT}/eval2/predictions.csv RESULT_VARIABLE differ)
if(differ)
  message(FATAL_ERROR "the models of --threads=1 and --threads=2 predict differently")
endif()
message("1 and 2 threads, default shards: identical predictions")
