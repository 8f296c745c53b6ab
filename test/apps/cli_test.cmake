# Runs the fcgrasp binary as a user would and checks exit codes and output.
# -DFCGRASP=path/to/fcgrasp -DOUT=scratch/dir
file(MAKE_DIRECTORY ${OUT})

function(expect_run code pattern)
  execute_process(COMMAND ${FCGRASP} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL code)
    message(FATAL_ERROR "fcgrasp ${ARGN}: exit ${rc}, expected ${code}\n${out}${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${pattern}")
    message(FATAL_ERROR "fcgrasp ${ARGN}: output lacks '${pattern}':\n${out}${err}")
  endif()
  message(STATUS "fcgrasp ${ARGN}: exit ${rc} as expected")
endfunction()

expect_run(0 "found 3 of 3 grasps" plan --object sphere --grasps 3 --json ${OUT}/sphere.json)
file(READ ${OUT}/sphere.json json)
string(JSON n LENGTH "${json}" grasps)
string(JSON test GET "${json}" grasps 0 test)
if(NOT n EQUAL 3 OR NOT test STREQUAL "basis")
  message(FATAL_ERROR "sphere.json: ${n} grasps, test '${test}'")
endif()
expect_run(0 "cylinder \\(986 points\\)" plan --object cylinder)
expect_run(1 "no force-closure grasp found: iteration limit" plan --threshold 0.999 --max-iterations 100)
expect_run(2 "mu must be finite and > 0, got -1" plan --mu -1)
expect_run(2 "unknown verb 'plam'" plam)
expect_run(2 "usage: fcgrasp VERB" )
expect_run(0 "usage: fcgrasp plan" plan --help)
