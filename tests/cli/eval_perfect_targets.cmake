# `ssli eval --predictions` with perfect target-only predictions: each
# scene's AGENT future (steps 20..49 of the CSV, 1 mode, p = 1) written as a
# predictions.csv, scored against the labeled cache of the same scenes.
# Expected: minFDE ~ 0 (the cache keeps the truth as float32 in the target
# frame), no miss, CAM not available (null: one agent per scene), every scene scored,
# every interacting agent counted as unpredicted (so i-minFDE_6 is null);
# per agent class, the targets alone, each ~0.
#
#   cmake -DSSLI=ssli -DSCENES=dir -DCACHE=dataset.cache -DOUT=dir -P eval_perfect_targets.cmake
include(${CMAKE_CURRENT_LIST_DIR}/eval_json.cmake)

file(MAKE_DIRECTORY "${OUT}")
file(GLOB scene_files "${SCENES}/*.csv")
list(LENGTH scene_files num_scenes)
set(rows "scene,track,mode,prob,step,x,y\n")
foreach(csv ${scene_files})
  get_filename_component(scene "${csv}" NAME_WE)
  file(STRINGS "${csv}" agent_rows REGEX ",AGENT,")  # the fixture lists rows by time
  list(LENGTH agent_rows n)
  if(NOT n EQUAL 50)
    message(FATAL_ERROR "${csv}: ${n} AGENT rows, expected 50")
  endif()
  foreach(step RANGE 1 30)
    math(EXPR index "19 + ${step}")
    list(GET agent_rows ${index} row)
    string(REPLACE "," ";" fields "${row}")
    list(GET fields 1 track)
    list(GET fields 3 x)
    list(GET fields 4 y)
    string(APPEND rows "${scene},${track},0,1,${step},${x},${y}\n")
  endforeach()
endforeach()
file(WRITE "${OUT}/perfect_targets.csv" "${rows}")

eval_run("${SSLI}" eval "--predictions=${OUT}/perfect_targets.csv" "--data=${CACHE}"
         "--out=${OUT}" --threads=2)
eval_read_json(json "${OUT}/metrics.json")
eval_check_keys("${json}")
eval_expect("${json}" ${num_scenes} counts scenes)
eval_expect("${json}" ${num_scenes} counts agents)
eval_expect("${json}" 0 eval scenes_skipped)
eval_expect("${json}" 0.0 MR_6)
eval_expect("${json}" 0.0 MR_1)
eval_expect("${json}" "" CAM_6)  # null: one agent per scene, so CAM is not available
eval_expect("${json}" "" curated CAM_6)
eval_expect("${json}" "" i_minFDE_6_all)  # null: no interacting agent predicted
string(JSON pairs GET "${json}" counts pairs)
eval_expect("${json}" ${pairs} eval pairs_unpredicted)
if(pairs LESS 1)
  message(FATAL_ERROR "the fixture should have interacting pairs, counts.pairs = ${pairs}")
endif()
string(JSON interactive GET "${json}" counts interactive_scenes)
eval_expect("${json}" ${interactive} curated scenes)
string(JSON curated_fde GET "${json}" curated minFDE_6)
foreach(key minFDE_6 minADE_6 minFDE_1 brier_minFDE_6)
  string(JSON value GET "${json}" ${key})
  if(value STREQUAL "" OR value GREATER_EQUAL 0.001 OR curated_fde GREATER_EQUAL 0.001)
    message(FATAL_ERROR "${key} = ${value} (curated minFDE_6 ${curated_fde}): perfect "
                        "predictions should give ~0")
  endif()
endforeach()
# Per agent class: only the targets are predicted, so each class's agents are
# its targets, the counts add up to the scenes, and every error is ~0.
string(JSON num_classes ERROR_VARIABLE missing LENGTH "${json}" per_class)
if(missing OR num_classes LESS 1)
  message(FATAL_ERROR "metrics.json lacks per_class (or it is empty): ${missing}")
endif()
string(JSON type ERROR_VARIABLE missing TYPE "${json}" curated per_class)
if(missing OR NOT type STREQUAL "OBJECT")
  message(FATAL_ERROR "metrics.json lacks the object curated.per_class")
endif()
set(class_total 0)
math(EXPR last_class "${num_classes} - 1")
foreach(i RANGE ${last_class})
  string(JSON cls MEMBER "${json}" per_class ${i})
  string(JSON agents GET "${json}" per_class ${cls} agents count)
  eval_expect("${json}" ${agents} per_class ${cls} targets count)
  eval_expect("${json}" 0 per_class ${cls} partial_future)
  eval_expect("${json}" 0.0 per_class ${cls} agents MR_6)
  string(JSON fde GET "${json}" per_class ${cls} agents minFDE_6)
  if(fde GREATER_EQUAL 0.001)
    message(FATAL_ERROR "per_class.${cls}.agents.minFDE_6 = ${fde}: should be ~0")
  endif()
  math(EXPR class_total "${class_total} + ${agents}")
endforeach()
if(NOT class_total EQUAL num_scenes)
  message(FATAL_ERROR "per_class agent counts add up to ${class_total}, not ${num_scenes}")
endif()
message("perfect target predictions of ${num_scenes} scenes: OK")
