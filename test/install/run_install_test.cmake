# Installs the built tree into a scratch prefix, then configures, builds and runs the consumer
# project against it with find_package(fcgrasp).
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
# The installed tool finds its point-cloud plugin in the prefix (a file needs it).
if(EXISTS ${WORK_DIR}/prefix/bin/fcgrasp)
  execute_process(COMMAND ${WORK_DIR}/prefix/bin/fcgrasp plan ${SOURCE_DIR}/../../data/025_mug.ply
                          --grasps 1
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "found 1 of 1 grasps")
    message(FATAL_ERROR "the installed fcgrasp on the mug: exit ${rc}\n${out}${err}")
  endif()
  message(STATUS "the installed fcgrasp loads its plugin from the prefix")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
    # The library's own compilers: an instrumented build's exported sanitizer options are theirs.
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
# The C++ example the README and docs/cpp.md quote (examples/cpp), against the same prefix, on
# the mug: it plans 5 grasps and proves each with the exact checker (exit 0 only then).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/../../examples/cpp -B ${WORK_DIR}/example -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_C_COMPILER=${C_COMPILER} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run(${WORK_DIR}/example/plan_file ${SOURCE_DIR}/../../data/025_mug.ply 5)
