# Builds the package as a legacy stack does: a catkin workspace whose src/fcgrasp links to this
# tree, built with catkin_make, then checks that the nodelet, the node and the messages are there.
# -C names the workspace: catkin_make takes $PWD, not the working directory, as its base path.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/src)
file(CREATE_LINK ${SOURCE_DIR} ${WORK_DIR}/src/fcgrasp SYMBOLIC)
# Only a ROS user's options: the workspace build leaves out the tool, the benches and the tests by
# itself (the top-level CMakeLists.txt). LAUNCHER is the calling build's compiler launcher.
set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
execute_process(
  COMMAND catkin_make -C ${WORK_DIR} -DPYTHON_EXECUTABLE=/usr/bin/python3
          -DCMAKE_BUILD_TYPE=Release ${launcher} -j2
  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "catkin_make failed (${rc}):\n${out}\n${err}")
endif()
foreach(f devel/lib/libfcgrasp_nodelet.so devel/lib/fcgrasp/grasp_planner_node
          devel/lib/fcgrasp/cloud_file_publisher devel/include/fcgrasp/ForceClosureGraspArray.h
          devel/include/fcgrasp/PlanForceClosureGrasps.h devel/include/fcgrasp/PlannerConfig.h)
  if(NOT EXISTS ${WORK_DIR}/${f})
    message(FATAL_ERROR "catkin_make did not produce ${f}")
  endif()
endforeach()
# ... and nothing a catkin user does not build.
foreach(f build/fcgrasp/bin/fcgrasp build/fcgrasp/bin/synthesis_test
          build/fcgrasp/bin/fcgrasp_micro_benchmarks devel/lib/fcgrasp/fcgrasp_latency_bench)
  if(EXISTS ${WORK_DIR}/${f})
    message(FATAL_ERROR "catkin_make built ${f}, which a catkin user does not need")
  endif()
endforeach()
message(STATUS "catkin_make built the nodelet, the node and the messages in ${WORK_DIR}")
