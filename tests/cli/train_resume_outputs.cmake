# A run stopped by --max_steps mid-epoch and resumed leaves best.ckpt and
# last.ckpt byte-identical to an uninterrupted run's (solver/net_trainer.cc:
# the stop's validation is off the --val_every schedule and does not compete
# for best.ckpt; the resumed run gives an earlier best.ckpt its options).
# Validated only at the end (--val_every=0) on another cache, the stop's
# validation at step 4 beats the end's at step 6: an earlier trainer kept
# the step-4 weights as best.ckpt, which this test caught.
#   cmake -DSSLI=... -DCACHE=labeled.cache -DVAL=other_labeled.cache -DOUT=dir -P train_resume_outputs.cmake
file(REMOVE_RECURSE ${OUT})
# 5 scenes, batch 2: 3 steps per epoch; 2 epochs = 6 steps.
set(common train "--train=${CACHE}" "--val=${VAL}" --variant=baseline --epochs=2
    --batch_size=2 --seed=3 --threads=1 --net_width=16 --val_every=0)
function(run)
  execute_process(COMMAND "${SSLI}" ${common} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ssli ${ARGN}: exit ${rc}\n${out}\n${err}")
  endif()
endfunction()
# A checkpoint records its run's options, RUN_DIR included: both runs use one
# directory, the uninterrupted one moved aside.
run("--out=${OUT}/run")
file(RENAME ${OUT}/run ${OUT}/whole)
run("--out=${OUT}/run" --max_steps=4)
run("--out=${OUT}/run" --resume)
foreach(file best.ckpt last.ckpt)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/run/${file}
                          ${OUT}/whole/${file} RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "stopped + resumed: ${file} differs from the uninterrupted run's")
  endif()
endforeach()
message("stopped at step 4 and resumed: best.ckpt and last.ckpt identical to the uninterrupted run")
