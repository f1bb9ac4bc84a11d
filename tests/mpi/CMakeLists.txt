# Split runs (job-array parts, --shard/--merge) and multi-rank runs of the
# data-parallel commands (solver/rank_group.h), on the labeled real samples
# and the short training run of tests/cli (fixtures train_labels, train_run).
set(SHARD_SAMPLE ${PROJECT_SOURCE_DIR}/tests/data/argoverse_sample/data)
set(SHARD_CACHE ${CMAKE_BINARY_DIR}/tests/cli/train_labels/dataset.cache)
set(SHARD_MODEL ${CMAKE_BINARY_DIR}/tests/cli/train_run/last.ckpt)
foreach(case label eval)
  add_test(NAME shards.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shards_test.sh $<TARGET_FILE:ssli> ${SHARD_SAMPLE}
                   ${SHARD_CACHE} ${SHARD_MODEL} ${CMAKE_CURRENT_BINARY_DIR} ${case})
  set_tests_properties(shards.${case} PROPERTIES FIXTURES_REQUIRED "train_labels;train_run")
endforeach()

# A build without MPI, beside this one (so that ccache serves its objects):
# `ssli` only, trained as one rank.
add_test(NAME mpi.no_mpi_build
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/no_mpi_build_test.sh $<TARGET_FILE:ssli>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}-nompi ${SHARD_CACHE}
                 "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(mpi.no_mpi_build PROPERTIES
  FIXTURES_REQUIRED train_labels TIMEOUT 1500 PROCESSORS 2
  PASS_REGULAR_EXPRESSION "no-MPI build: ssli links no libmpi")

# Multi-rank tests: only where Open MPI was built in and mpirun is on PATH.
find_program(SSLI_MPIRUN mpirun)
if(NOT SSLI_HAVE_MPI OR NOT SSLI_MPIRUN)
  message(STATUS "MPI tests skipped (Open MPI or mpirun not found)")
  return()
endif()
foreach(case identity buckets resume killed_rank bad_record)
  add_test(NAME mpi.train_${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_train_test.sh $<TARGET_FILE:ssli>
                   ${SHARD_CACHE} ${CMAKE_CURRENT_BINARY_DIR} ${case})
  set_tests_properties(mpi.train_${case} PROPERTIES
    FIXTURES_REQUIRED train_labels TIMEOUT 300 RUN_SERIAL TRUE)
endforeach()
add_test(NAME mpi.eval_ranks
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shards_test.sh $<TARGET_FILE:ssli> ${SHARD_SAMPLE}
                 ${SHARD_CACHE} ${SHARD_MODEL} ${CMAKE_CURRENT_BINARY_DIR} eval_ranks)
set_tests_properties(mpi.eval_ranks PROPERTIES
  FIXTURES_REQUIRED "train_labels;train_run" TIMEOUT 300 RUN_SERIAL TRUE)
# The gradient sum overlapped with the backward sweep: bit-identical to the
# sum after it for several bucket plans; a failure with sums in flight stops
# every rank.
add_executable(gradient_buckets_test gradient_buckets_test.cc)
target_link_libraries(gradient_buckets_test PRIVATE ssli_solver ssli_nets)
foreach(case identity abandon killed)
  add_test(NAME mpi.gradient_buckets_${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gradient_buckets_test.sh
                   $<TARGET_FILE:gradient_buckets_test> ${case})
  set_tests_properties(mpi.gradient_buckets_${case} PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endforeach()
