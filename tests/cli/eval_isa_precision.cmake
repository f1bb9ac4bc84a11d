# The AVX2 path on an AVX-512 machine, and bf16 (nets/kernels/kernels.h,
# nets/precision.h): `ssli eval --model` with the kernels and oneDNN capped
# at AVX2 (SSLI_MAX_CPU_ISA=AVX2 ONEDNN_MAX_CPU_ISA=AVX2) gives the metrics of
# the uncapped run in MODEL_OUT within float tolerance, and refuses
# --precision=bf16. Where the CPU has native bf16, a bf16 run gives the same
# bytes twice and metrics close to float32's (bfloat16 keeps 8 significant
# bits, so a prediction moves by ~0.4 % of its size at most per product).
#
#   cmake -DSSLI=ssli -DMODEL=ckpt -DCACHE=dataset.cache -DMODEL_OUT=dir -DOUT=dir
#         -P eval_isa_precision.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

set(capped ${CMAKE_COMMAND} -E env SSLI_MAX_CPU_ISA=AVX2 ONEDNN_MAX_CPU_ISA=AVX2)
set(eval_args eval "--model=${MODEL}" "--data=${CACHE}" --threads=2 --eval_batch_size=3)

# Fails unless each metric in `a` and `b` agrees within relative * (1 + |a|)
# (awk does the float arithmetic cmake lacks).
function(expect_close a b relative what)
  foreach(key minADE_1 minFDE_1 minADE_6 minFDE_6 brier_minFDE_6)
    string(JSON x GET "${a}" ${key})
    string(JSON y GET "${b}" ${key})
    execute_process(COMMAND awk "BEGIN { d = ${x} - (${y}); a = ${x}; if (d < 0) d = -d; if (a < 0) a = -a; exit !(d <= ${relative} * (1 + a)) }"
                    RESULT_VARIABLE far)
    if(far)
      message(FATAL_ERROR "${what}: ${key} = ${y}, reference ${x} (relative tolerance ${relative})")
    endif()
  endforeach()
endfunction()

eval_read_json(reference "${MODEL_OUT}/metrics.json")

eval_run(${capped} "${SSLI}" ${eval_args} "--out=${OUT}/avx2")
eval_read_json(avx2 "${OUT}/avx2/metrics.json")
expect_close("${reference}" "${avx2}" 1e-4 "AVX2-capped run")
string(JSON isa GET "${avx2}" eval isa)
if(NOT isa MATCHES "kernels x86-64-v3.* avx2, bf16 none")
  message(FATAL_ERROR "the capped run reports isa '${isa}'")
endif()

execute_process(COMMAND ${capped} "${SSLI}" ${eval_args} "--out=${OUT}/avx2_bf16" --precision=bf16
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--precision=bf16: bf16 needs a CPU with AVX512_BF16")
  message(FATAL_ERROR "bf16 under an AVX2 cap: exit ${rc}, stderr: ${err}")
endif()

string(JSON isa GET "${reference}" eval isa)
if(isa MATCHES "bf16 native")
  eval_run("${SSLI}" ${eval_args} "--out=${OUT}/bf16" --precision=bf16)
  eval_run("${SSLI}" ${eval_args} "--out=${OUT}/bf16_again" --precision=bf16)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${OUT}/bf16/predictions.csv"
                          "${OUT}/bf16_again/predictions.csv" RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "two bf16 runs wrote different predictions.csv")
  endif()
  eval_read_json(bf16 "${OUT}/bf16/metrics.json")
  expect_close("${reference}" "${bf16}" 0.02 "bf16 run")
  message("AVX2 path and bf16: metrics agree")
else()
  message("AVX2 path: metrics agree (no native bf16 here: bf16 not run)")
endif()
