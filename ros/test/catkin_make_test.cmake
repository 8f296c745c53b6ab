# Builds the package as a legacy stack does: a catkin workspace whose src/fcgrasp links to this
# tree, built with catkin_make, then checks that the nodelet, the node and the messages are there.
# -C names the workspace: catkin_make takes $PWD, not the working directory, as its base path.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/src)
file(CREATE_LINK ${SOURCE_DIR} ${WORK_DIR}/src/fcgrasp SYMBOLIC)
execute_process(
  COMMAND catkin_make -C ${WORK_DIR} -DPYTHON_EXECUTABLE=/usr/bin/python3 -DFCGRASP_BUILD_TESTS=OFF
          -DCMAKE_BUILD_TYPE=Release -j2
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
message(STATUS "catkin_make built the nodelet, the node and the messages in ${WORK_DIR}")
