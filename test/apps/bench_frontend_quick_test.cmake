# Runs `fcgrasp bench frontend --quick` on ../shared/data (skipped, with a message, without it)
# and checks the robustness figures it writes: every key, the defaults holding at least as
# often as the settings before, and the unoriented files planning like their oriented copies.
if(NOT IS_DIRECTORY ${DATA}/ycb)
  message(STATUS "SKIPPED: no shared data at ${DATA} (ycb/ missing)")
  return()
endif()
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${FCGRASP} bench frontend --quick --data ${DATA} --json ${OUT}/frontend.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fcgrasp bench frontend --quick: exit ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")
file(READ ${OUT}/frontend.json json)
foreach(path "robustness defaults rate" "robustness defaults median_tolerance_deg"
        "robustness defaults grasps_per_second"
        "robustness_targets pooled_rate" "robustness_targets speed_ratio"
        "robustness_objects 0 bound_coverage" "robustness_objects 0 excluded_normal_error"
        "robustness_objects 0 roughness_median_deg" "robustness_objects 0 resolved_coverage"
        "robustness_objects 0 ideal_false_exclusions"
        "bound_targets worst_resolved_coverage"
        "unoriented_files success_oriented" "unoriented_files success_unoriented")
  separate_arguments(keys UNIX_COMMAND "${path}")
  string(JSON v GET "${json}" ${keys})
  if(v STREQUAL "" OR v STREQUAL "null")
    message(FATAL_ERROR "frontend.json lacks ${path}")
  endif()
endforeach()
string(JSON now GET "${json}" robustness defaults closing)
string(JSON now_n GET "${json}" robustness defaults planned)
string(JSON before GET "${json}" robustness "before (no confidence)" closing)
string(JSON before_n GET "${json}" robustness "before (no confidence)" planned)
if(now_n EQUAL 0 OR NOT now EQUAL now_n)
  message(FATAL_ERROR "at the defaults ${now} of ${now_n} grasps hold with the true normals")
endif()
string(JSON a GET "${json}" unoriented_files success_oriented)
string(JSON b GET "${json}" unoriented_files success_unoriented)
string(JSON limit GET "${json}" unoriented_files time_limit_reached)
if(NOT a STREQUAL b OR limit)
  message(FATAL_ERROR "unoriented files: ${b} against ${a} oriented, time limit ${limit}")
endif()
message(STATUS "defaults: ${now} / ${now_n} hold, before: ${before} / ${before_n}")
# The ideal estimator's allowances cover 95% of the first object's points (0 when none did).
string(JSON ideal GET "${json}" robustness_objects 0 ideal_coverage)
if(ideal LESS 0.95)
  message(FATAL_ERROR "the ideal estimator covers ${ideal} of the first object's points")
endif()
