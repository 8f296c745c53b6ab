# The ROS 1 adapter: message conversion, the nodelet, a standalone node, a cloud-file publisher,
# and their rostests. roscpp and PCL headers stay in these few translation units.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# PointCloud2 <-> Surface, and the planning call the nodelet and the service share.
add_library(fcgrasp_ros STATIC src/cloud_conversion.cc)
target_include_directories(fcgrasp_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
target_link_libraries(fcgrasp_ros PUBLIC fcgrasp::pcl fcgrasp::hand fcgrasp::core ${catkin_LIBRARIES})
add_dependencies(fcgrasp_ros ${PROJECT_NAME}_generate_messages_cpp)
set_target_properties(fcgrasp_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
fcgrasp_warnings(fcgrasp_ros)
target_sources(fcgrasp_ros PRIVATE src/grasp_planning.cc src/view_merging.cc)

# The nodelet plugin (fcgrasp/GraspPlannerNodelet, nodelet_plugins.xml).
add_library(fcgrasp_nodelet SHARED src/grasp_planner_nodelet.cc)
target_link_libraries(fcgrasp_nodelet PRIVATE fcgrasp_ros)
add_dependencies(fcgrasp_nodelet ${PROJECT_NAME}_gencfg)
fcgrasp_warnings(fcgrasp_nodelet)

add_executable(grasp_planner_node src/grasp_planner_node.cc)
target_link_libraries(grasp_planner_node PRIVATE ${catkin_LIBRARIES})
add_executable(cloud_file_publisher src/cloud_file_publisher.cc)
target_link_libraries(cloud_file_publisher PRIVATE fcgrasp_ros)
fcgrasp_warnings(cloud_file_publisher)

install(TARGETS fcgrasp_nodelet
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS grasp_planner_node cloud_file_publisher
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/ros)

if(BUILD_TESTING AND FCGRASP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(rostest REQUIRED)
  # The conversion of messages, without a master.
  add_executable(cloud_conversion_test test/cloud_conversion_test.cc)
  target_link_libraries(cloud_conversion_test PRIVATE fcgrasp_ros GTest::gtest_main)
  add_test(NAME cloud_conversion_test COMMAND cloud_conversion_test)
  # pluginlib finds the plugin through rospack, with no master.
  add_executable(plugin_test test/plugin_test.cc)
  target_link_libraries(plugin_test PRIVATE ${catkin_LIBRARIES} GTest::gtest_main)
  add_dependencies(plugin_test fcgrasp_nodelet)
  add_test(NAME plugin_test COMMAND plugin_test)
  set(FCGRASP_PLUGIN_TEST_ENV
    "ROS_PACKAGE_PATH=${PROJECT_SOURCE_DIR};CMAKE_PREFIX_PATH=${CATKIN_DEVEL_PREFIX};ROS_HOME=${PROJECT_BINARY_DIR}/ros_home")
  if(FCGRASP_SANITIZE)
    # The test passes, then LeakSanitizer's exit-time check crashed once in its own tracer thread
    # ("Tracer caught signal 11", after class_loader had unloaded the plugin), in 1 of about 40
    # instrumented runs; 35 reruns under load did not repeat it. ASan still checks every access.
    list(APPEND FCGRASP_PLUGIN_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(plugin_test PROPERTIES ENVIRONMENT "${FCGRASP_PLUGIN_TEST_ENV}")
  # End to end through a nodelet manager (rostest starts its own master).
  add_executable(planner_rostest test/planner_rostest.cc)
  target_link_libraries(planner_rostest PRIVATE fcgrasp_ros ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(planner_rostest fcgrasp_nodelet)
  add_rostest(test/planner.test DEPENDENCIES planner_rostest fcgrasp_nodelet)
  add_rostest(test/planner_node.test DEPENDENCIES planner_rostest grasp_planner_node
    fcgrasp_nodelet)
  # Views merged through tf2 in ~fixed_frame (static and moving transforms, a missing one).
  add_executable(views_rostest test/views_rostest.cc)
  target_link_libraries(views_rostest PRIVATE fcgrasp_ros ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(views_rostest fcgrasp_nodelet)
  add_rostest(test/views.test DEPENDENCIES views_rostest fcgrasp_nodelet)
  add_executable(single_view_rostest test/single_view_rostest.cc)
  target_link_libraries(single_view_rostest PRIVATE fcgrasp_ros ${catkin_LIBRARIES} GTest::gtest)
  target_include_directories(single_view_rostest PRIVATE ${PROJECT_SOURCE_DIR}/test)
  add_dependencies(single_view_rostest fcgrasp_nodelet)
  add_rostest(test/single_view.test DEPENDENCIES single_view_rostest fcgrasp_nodelet)
  # A hand's URDF as ~hand_description and through planner.launch; the answers checked by FK.
  add_executable(hand_rostest test/hand_rostest.cc)
  target_link_libraries(hand_rostest PRIVATE fcgrasp_ros ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(hand_rostest fcgrasp_nodelet)
  add_rostest(test/hand.test DEPENDENCIES hand_rostest fcgrasp_nodelet)
  add_executable(demo_rostest test/demo_rostest.cc)
  target_link_libraries(demo_rostest PRIVATE fcgrasp::core ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(demo_rostest ${PROJECT_NAME}_generate_messages_cpp)
  add_rostest(test/demo.test DEPENDENCIES demo_rostest cloud_file_publisher fcgrasp_nodelet)
  # The ROS example (examples/ros/grasp_client.py, rospy) against demo.launch, so that the
  # documented client cannot rot. The normal build only: it tests the example, not the nodelet.
  if(NOT FCGRASP_SANITIZE)
    add_test(NAME ros_example_client
      COMMAND bash ${PROJECT_SOURCE_DIR}/test/ros_example_client.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(ros_example_client PROPERTIES TIMEOUT 300)
  endif()
  if(FCGRASP_SANITIZE)
    # Debian's nodelet manager and rostest's Python processes are not instrumented, yet they load
    # our instrumented nodelet: the ASan runtime has to come first in the process, so it is
    # preloaded into everything rostest starts (ASan refuses to start otherwise: "ASan runtime
    # does not come first in initial library list"). Leak detection is off there: it would
    # report the Python interpreter's and roscpp's deliberate at-exit leaks, and fail the
    # launch. Our own executables (gtests, the node, the publisher) keep it everywhere else.
    # FCGRASP_ASAN_RUNTIME: the top-level CMakeLists.txt finds it.
    # The nodelet's ~time_limit counts from a cloud's arrival, the front end included, which
    # this build runs several times slower (its table, normals and completion took most of the
    # 2 s): every rostest reads FCGRASP_ROSTEST_TIME_LIMIT (its .test file) and plans with 20 s
    # here, at its own default elsewhere (an estimated-normals cloud took 2.1 s of the planner
    # tests' 5 s here, 0.14 s in the normal build).
    foreach(test planner planner_node demo views single_view hand)
      set_tests_properties(_ctest_${PROJECT_NAME}_rostest_ros_test_${test}.test PROPERTIES
        ENVIRONMENT
        "LD_PRELOAD=${FCGRASP_ASAN_RUNTIME};ASAN_OPTIONS=detect_leaks=0;FCGRASP_ROSTEST_TIME_LIMIT=20")
    endforeach()
  endif()
endif()

# Latency and memory of the nodelet (ros/bench/run_latency_bench.sh runs it with a master).
if(FCGRASP_BUILD_TOOLS)
  add_executable(fcgrasp_latency_bench bench/latency_bench.cc)
  target_link_libraries(fcgrasp_latency_bench PRIVATE fcgrasp_ros ${catkin_LIBRARIES})
  add_dependencies(fcgrasp_latency_bench fcgrasp_nodelet)
  fcgrasp_warnings(fcgrasp_latency_bench)
  # Its quick run: every answer holds grasps (the figures are printed, not asserted). The scan
  # is the shared data's; without it only the 10k cloud is sent.
  if(BUILD_TESTING AND FCGRASP_BUILD_TESTS AND NOT FCGRASP_SANITIZE)
    add_test(NAME latency_bench_quick
      COMMAND bash ${PROJECT_SOURCE_DIR}/ros/bench/run_latency_bench.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR}/../shared/data/scans/table_scene_mug_stereo_textured.pcd
              --quick --json ${PROJECT_BINARY_DIR}/latency_bench_quick.json)
    set_tests_properties(latency_bench_quick PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
    # `./dev.sh bench --quick`'s script: every bench in its quick mode into build/figures/
    # (never over docs/figures.md), so that the figures' script cannot rot. Figures are not
    # asserted. Here because it runs the latency bench too.
    add_test(NAME figures_quick
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/figures.py --quick
              --build ${PROJECT_BINARY_DIR})
    set_tests_properties(figures_quick PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 600 RUN_SERIAL TRUE PASS_REGULAR_EXPRESSION "figures: wrote")
  endif()
endif()

if(BUILD_TESTING AND FCGRASP_BUILD_TESTS)
  # The legacy route: catkin_make in a workspace, which builds what a catkin user gets (the
  # libraries, the nodelet, the node, the messages; not the tool, the benches or the tests), with
  # this build's compiler launcher (ccache when dev.sh found it).
  find_program(FCGRASP_CATKIN_MAKE catkin_make)
  # Not in the sanitizer build: it builds its own uninstrumented copy of the package in a
  # scratch workspace (nothing of this build is tested), and the normal build runs it already.
  if(FCGRASP_CATKIN_MAKE AND NOT FCGRASP_SANITIZE)
    add_test(NAME catkin_make_test
      COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
              -DWORK_DIR=${PROJECT_BINARY_DIR}/catkin_ws
              "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}" -P ${CMAKE_CURRENT_SOURCE_DIR}/test/catkin_make_test.cmake)
    # A build of its own (two minutes without ccache): started first, beside the agreement tests.
    set_tests_properties(catkin_make_test PROPERTIES LABELS slow COST 1000)
  endif()
endif()
