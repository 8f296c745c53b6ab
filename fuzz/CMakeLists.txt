# The fuzz targets (fuzz/*_target.cc) as a library: the libFuzzer binaries link it
# (FCGRASP_BUILD_FUZZERS=ON, clang; fuzz/run.sh builds and runs them), and so does the regression
# test test/fuzz/fuzz_regression_test.cc, which replays every committed input (the seed corpora
# fuzz/corpus/<target>/ and the crashes found, fuzz/regressions/<target>/) in every build.
add_library(fcgrasp_fuzz_targets STATIC targets.cc load_surface_target.cc planner_target.cc)
target_include_directories(fcgrasp_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/pcl_frontend/src)
target_link_libraries(fcgrasp_fuzz_targets PUBLIC fcgrasp::pcl fcgrasp::core)
fcgrasp_warnings(fcgrasp_fuzz_targets)

# PointCloud2 messages: the message headers come from Debian's ROS packages (header only, no
# catkin needed), and the conversion is compiled in.
find_path(FCGRASP_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h)
if(FCGRASP_SENSOR_MSGS_INCLUDE)
  target_sources(fcgrasp_fuzz_targets PRIVATE cloud_target.cc
    ${PROJECT_SOURCE_DIR}/ros/src/cloud_conversion.cc)
  target_include_directories(fcgrasp_fuzz_targets SYSTEM PRIVATE ${FCGRASP_SENSOR_MSGS_INCLUDE})
  target_include_directories(fcgrasp_fuzz_targets PRIVATE ${PROJECT_SOURCE_DIR}/ros/src)
  target_compile_definitions(fcgrasp_fuzz_targets PUBLIC FCGRASP_FUZZ_CLOUD)
else()
  message(STATUS "fcgrasp: sensor_msgs/PointCloud2.h not found (libsensor-msgs-dev): no fuzz_cloud")
endif()

if(FCGRASP_BUILD_FUZZERS)
  set(fuzzers fuzz_load_pcd fuzz_load_ply fuzz_load_obj fuzz_load_stl fuzz_load_off
    fuzz_load_xyz fuzz_planner)
  if(FCGRASP_SENSOR_MSGS_INCLUDE)
    list(APPEND fuzzers fuzz_cloud)
  endif()
  foreach(name ${fuzzers})
    add_executable(${name} fuzzer_main.cc)
    target_compile_definitions(${name} PRIVATE FCGRASP_FUZZ_TARGET=${name})
    # libFuzzer's main; the libraries are instrumented by the top-level -fsanitize=fuzzer-no-link.
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES FCGRASP_STATIC_ASAN ON)  # CMakeLists.txt says why
    target_link_libraries(${name} PRIVATE fcgrasp_fuzz_targets)
    fcgrasp_warnings(${name})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
