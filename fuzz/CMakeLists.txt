# libFuzzer targets (FCGRASP_BUILD_FUZZERS=ON, clang): fuzz/run.sh builds and runs them; each has
# its seed corpus in fuzz/corpus/<target>/ and, for the text formats, a dictionary in fuzz/dict/.
# The libraries they link are instrumented by the top-level CMakeLists (-fsanitize=fuzzer-no-link
# plus ASan and UBSan); these executables add libFuzzer's main.
set(FCGRASP_FUZZERS)

function(fcgrasp_fuzzer name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE fcgrasp::core)
  fcgrasp_warnings(${name})
  set(FCGRASP_FUZZERS ${FCGRASP_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

# Every file reader, one binary per format (the reader LoadSurface picks by extension).
foreach(format pcd ply obj stl off xyz)
  fcgrasp_fuzzer(fuzz_load_${format} load_surface_fuzzer.cc)
  target_compile_definitions(fuzz_load_${format} PRIVATE FCGRASP_FUZZ_FORMAT=${format})
  target_include_directories(fuzz_load_${format} PRIVATE ${PROJECT_SOURCE_DIR}/pcl_frontend/src)
  target_link_libraries(fuzz_load_${format} PRIVATE fcgrasp::pcl)
endforeach()

fcgrasp_fuzzer(fuzz_planner planner_fuzzer.cc)

# PointCloud2 messages: the message headers come from Debian's ROS packages (header only, no
# catkin needed); cloud_conversion.cc is compiled in.
find_path(FCGRASP_SENSOR_MSGS_INCLUDE sensor_msgs/PointCloud2.h)
if(FCGRASP_SENSOR_MSGS_INCLUDE)
  fcgrasp_fuzzer(fuzz_cloud cloud_fuzzer.cc ${PROJECT_SOURCE_DIR}/ros/src/cloud_conversion.cc)
  target_include_directories(fuzz_cloud SYSTEM PRIVATE ${FCGRASP_SENSOR_MSGS_INCLUDE})
  target_include_directories(fuzz_cloud PRIVATE ${PROJECT_SOURCE_DIR}/ros/src)
  target_link_libraries(fuzz_cloud PRIVATE fcgrasp::pcl)
else()
  message(WARNING "fcgrasp: sensor_msgs/PointCloud2.h not found (libsensor-msgs-dev): no fuzz_cloud")
endif()

add_custom_target(fuzzers DEPENDS ${FCGRASP_FUZZERS})
