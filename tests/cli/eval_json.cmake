# Helpers of the `ssli eval` CLI checks (cmake -P scripts): run a command,
# read metrics.json, check its keys (SPEC §7).

# Runs the command; fails the script unless it exits with 0.
function(eval_run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${err}")
  endif()
endfunction()

# Reads a metrics.json into the variable `var`.
function(eval_read_json var path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "${path} was not written")
  endif()
  file(READ "${path}" text)
  set(${var} "${text}" PARENT_SCOPE)
endfunction()

# Fails unless `json` has every key metrics.json must have: the SPEC §7
# metrics at the top level, the target metrics and CAM under "curated",
# and the counts.
function(eval_check_keys json)
  foreach(key minADE_1 minFDE_1 MR_1 minADE_6 minFDE_6 MR_6 brier_minFDE_6 i_minFDE_6_all
              i_minFDE_6_strong ni_minFDE_6 CAM_1 CAM_6)
    string(JSON type ERROR_VARIABLE missing TYPE "${json}" ${key})
    if(missing)
      message(FATAL_ERROR "metrics.json lacks the top-level key ${key}")
    endif()
  endforeach()
  foreach(key minADE_1 minFDE_1 MR_1 minADE_6 minFDE_6 MR_6 brier_minFDE_6 CAM_1 CAM_6 scenes)
    string(JSON type ERROR_VARIABLE missing TYPE "${json}" curated ${key})
    if(missing)
      message(FATAL_ERROR "metrics.json lacks curated.${key}")
    endif()
  endforeach()
  foreach(key scenes agents pairs)
    string(JSON type ERROR_VARIABLE missing TYPE "${json}" counts ${key})
    if(missing)
      message(FATAL_ERROR "metrics.json lacks counts.${key}")
    endif()
  endforeach()
endfunction()

# Fails unless member `path...` of `json` equals `expected` (as text).
function(eval_expect json expected)
  string(JSON value GET "${json}" ${ARGN})
  if(NOT "${value}" STREQUAL "${expected}")
    message(FATAL_ERROR "metrics.json ${ARGN} = ${value}, expected ${expected}")
  endif()
endfunction()
