# Runs `fcgrasp bench singleview --quick` on ../shared/data (skipped, with a message, without it)
# and checks what it writes: every key of the issue's JSON, every grasp force closure on the
# model it was planned on, views that get grasps, grasps judged on the true mesh, both scans
# planned, and the view that no completion explains said so.
if(NOT IS_DIRECTORY ${DATA}/ycb)
  message(STATUS "SKIPPED: no shared data at ${DATA} (ycb/ missing)")
  return()
endif()
file(MAKE_DIRECTORY ${OUT})
# --time-limit 60: the views get grasps as the seed decides, not as the machine's speed does (the
# instrumented build runs about 18 times slower: 4.7 s a view, where the 5 s default cut one off).
execute_process(COMMAND ${FCGRASP} bench singleview --quick --time-limit 60 --data ${DATA}
                        --json ${OUT}/singleview.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fcgrasp bench singleview --quick: exit ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")
file(READ ${OUT}/singleview.json json)
foreach(path "views" "views_with_grasps" "grasps" "hold_on_true_mesh" "contact_error_mm median"
        "contact_error_mm p95" "seconds_per_view median" "objects 0 object" "objects 0 views"
        "objects 0 hold_on_true_mesh" "objects 0 contact_error_mm median"
        "force_closure_on_planned_model" "uncompletable_view message" "scans 0 seconds_median")
  separate_arguments(keys UNIX_COMMAND "${path}")
  string(JSON v GET "${json}" ${keys})
  if(v STREQUAL "" OR v STREQUAL "null")
    message(FATAL_ERROR "singleview.json lacks ${path}")
  endif()
endforeach()
string(JSON views GET "${json}" views)
string(JSON with GET "${json}" views_with_grasps)
string(JSON grasps GET "${json}" grasps)
string(JSON planned GET "${json}" force_closure_on_planned_model)
if(NOT planned EQUAL 1)
  message(FATAL_ERROR "a grasp is not force closure on the model it was planned on: ${planned}")
endif()
# Two views of each primitive-like object (a box, two oval bottles, an apple), one of them an
# oval bottle's narrow side: each gets grasps.
if(NOT with EQUAL views OR views LESS 8 OR grasps LESS 60)
  message(FATAL_ERROR "${with} of ${views} views got grasps (${grasps} grasps)")
endif()
string(JSON message GET "${json}" uncompletable_view message)
if(NOT message MATCHES "^no completion explains the view")
  message(FATAL_ERROR "the scatter view was not refused: ${message}")
endif()
string(JSON scans LENGTH "${json}" scans)
foreach(i RANGE 1)
  string(JSON found GET "${json}" scans ${i} grasps)
  if(NOT found EQUAL 10)
    message(FATAL_ERROR "scan ${i}: ${found} grasps, expected 10")
  endif()
endforeach()
