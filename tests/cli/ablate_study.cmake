# `ssli ablate` end to end on the SUMO fixture (SPEC §8): label the curated
# and the non-interactive validation scenes, run a tiny study (4 variants,
# 1 seed, 4 steps, width 8), check its outputs and the stop-gradient control
# (SPEC §6), that a second invocation resumes (nothing re-run, identical
# tables) and that a study directory refuses other options.
#
#   cmake -DSSLI=ssli -DSCENES=val_dir -DMAPS=maps_dir -DOUT=dir -P ablate_study.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

file(REMOVE_RECURSE "${OUT}")
eval_run("${SSLI}" label "--data=${SCENES}" "--map=${MAPS}" "--out=${OUT}/int"
         --select=interactive --threads=2)
eval_run("${SSLI}" label "--data=${SCENES}" "--map=${MAPS}" "--out=${OUT}/nonint"
         --select=non_interactive --threads=2)
set(study "${SSLI}" ablate "--train=${OUT}/int/dataset.cache" "--val=${OUT}/int/dataset.cache"
    "--nonint=${OUT}/nonint/dataset.cache" "--out=${OUT}/study" --seeds=1 --max_steps=4
    --batch_size=2 --net_width=8 --val_points=2 --variants=no_a2a,no_a2a_all,baseline,dm
    "--data=${SCENES}" "--map=${MAPS}")

execute_process(COMMAND ${study} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ssli ablate failed (${rc}):\n${err}")
endif()
foreach(f table1.md table1.json table2.md table2.json val_curve.svg qualitative.svg plan.json
          results/no_a2a.seed1.json results/no_a2a_all.seed1.json results/baseline.seed1.json
          results/dm.seed1.json)
  if(NOT EXISTS "${OUT}/study/${f}")
    message(FATAL_ERROR "ssli ablate did not write ${f}")
  endif()
endforeach()
# The figures parse as SVG (rsvg-convert renders them, as a person would look
# at them); the qualitative figure has its four columns (paper Fig. 4).
find_program(RSVG_CONVERT rsvg-convert REQUIRED)
foreach(figure val_curve qualitative)
  execute_process(COMMAND ${RSVG_CONVERT} -o "${OUT}/${figure}.png" "${OUT}/study/${figure}.svg"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${figure}.svg does not render: ${err}")
  endif()
endforeach()
file(READ "${OUT}/study/qualitative.svg" qualitative)
foreach(header ">Ground truth<" ">Baseline<" ">+ direction of movement<"
               ">interacting agents cut (not seen by the network)<")
  string(FIND "${qualitative}" "${header}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "qualitative.svg lacks the column header '${header}'")
  endif()
endforeach()
foreach(row "| No A2A | no | none | 1 |" "| Baseline | yes | none | 1 |"
            "| + direction of movement | yes | dm | 1 |" "bit-identical on seeds 1")
  string(FIND "${out}" "${row}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the printed tables lack '${row}'")
  endif()
endforeach()
eval_read_json(table1 "${OUT}/study/table1.json")
string(JSON identical GET "${table1}" control identical)
if(NOT identical)
  message(FATAL_ERROR "no_a2a and no_a2a_all differ: the stop-gradient leaks (SPEC §6)")
endif()
# The run's curve: validations at steps 2 and 4.
eval_read_json(dm "${OUT}/study/results/dm.seed1.json")
string(JSON points LENGTH "${dm}" curve)
string(JSON last_step GET "${dm}" curve 1 0)
if(NOT points EQUAL 2 OR NOT last_step EQUAL 4)
  message(FATAL_ERROR "dm.seed1 curve has ${points} points ending at step ${last_step}, want 2 / 4")
endif()

# Resuming a finished study re-runs nothing and reproduces the tables.
file(READ "${OUT}/study/table1.json" before)
execute_process(COMMAND ${study} RESULT_VARIABLE rc OUTPUT_VARIABLE again ERROR_VARIABLE err)
string(FIND "${again}" "4 done, 0 to run" at)
if(NOT rc EQUAL 0 OR at EQUAL -1)
  message(FATAL_ERROR "the second invocation did not resume (${rc}):\n${again}\n${err}")
endif()
file(READ "${OUT}/study/table1.json" after)
if(NOT before STREQUAL after)
  message(FATAL_ERROR "table1.json changed when resuming a finished study")
endif()

# --tables_only rewrites the same tables without training.
file(REMOVE "${OUT}/study/table1.json")
execute_process(COMMAND ${study} --tables_only RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
file(READ "${OUT}/study/table1.json" rewritten)
if(NOT rc EQUAL 0 OR NOT before STREQUAL rewritten)
  message(FATAL_ERROR "--tables_only did not reproduce table1.json (${rc}):\n${err}")
endif()

# Other options in the same directory are refused, naming plan.json.
execute_process(COMMAND "${SSLI}" ablate "--train=${OUT}/int/dataset.cache"
                        "--val=${OUT}/int/dataset.cache" "--out=${OUT}/study" --seeds=1 --max_steps=5
                        --batch_size=2 --net_width=8 --variants=baseline
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(FIND "${err}" "plan.json: this study was started with other options" at)
if(rc EQUAL 0 OR at EQUAL -1)
  message(FATAL_ERROR "a study with other options was not refused (${rc}):\n${err}")
endif()
message("ablate: 4 runs, tables, figures, control identical, resume and plan check ok")
