# The command-line tool's code, as a library so the tests can call it without a process.
add_library(fcgrasp_apps STATIC
  check_command.cc
  plan_arguments.cc
  plan_command.cc
  plan_report.cc
  progress.cc)
target_include_directories(fcgrasp_apps PUBLIC ${PROJECT_SOURCE_DIR})
# fcgrasp::pcl for the file readers and the pictures, which use no PCL; the point-cloud stages,
# which do, are reached through Pipeline() (pipeline.h).
target_link_libraries(fcgrasp_apps PUBLIC fcgrasp_cli fcgrasp::core fcgrasp::pcl)
set_target_properties(fcgrasp_apps PROPERTIES POSITION_INDEPENDENT_CODE ON)
fcgrasp_warnings(fcgrasp_apps)

# The point-cloud stages linked in: what the tests use (objects, linked into each test, so that
# fcgrasp_apps finds Pipeline() whatever the archive order).
add_library(fcgrasp_pipeline_linked OBJECT pipeline_linked.cc hand_placer.cc)
target_link_libraries(fcgrasp_pipeline_linked PUBLIC fcgrasp_apps)
fcgrasp_warnings(fcgrasp_pipeline_linked)

# The same stages as a plugin that the fcgrasp executable loads on first use, so that it starts
# without PCL's libraries (0.1 s of relocations at every start; the plugin's own few PCL
# libraries take about 20 ms to load, pcl_frontend/src/ransac_fit.h). It sits at the same path
# relative to the executable in the build tree and in the install tree.
set(FCGRASP_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/fcgrasp)
add_library(fcgrasp_pipeline MODULE pipeline_plugin_entry.cc pipeline_linked.cc hand_placer.cc)
set_target_properties(fcgrasp_pipeline PROPERTIES
  PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${FCGRASP_PLUGIN_DIR})
target_include_directories(fcgrasp_pipeline PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fcgrasp_pipeline PRIVATE fcgrasp::pcl fcgrasp::core)
fcgrasp_warnings(fcgrasp_pipeline)
install(TARGETS fcgrasp_pipeline LIBRARY DESTINATION ${FCGRASP_PLUGIN_DIR})

# The benchmarks (bench/) and the hand library (hand/) where this build has them: without them
# (./dev.sh demo), `fcgrasp bench` and `plan --hand` say so.
# The tests use the linked stages' libraries too (PUBLIC); the plugin keeps them (PRIVATE).
foreach(target_scope fcgrasp_pipeline_linked:PUBLIC fcgrasp_pipeline:PRIVATE)
  string(REPLACE ":" ";" target_scope ${target_scope})
  list(GET target_scope 0 target)
  list(GET target_scope 1 scope)
  if(TARGET fcgrasp_bench)
    target_link_libraries(${target} ${scope} fcgrasp_bench)
    target_compile_definitions(${target} PRIVATE FCGRASP_WITH_BENCH)
  endif()
  if(TARGET fcgrasp::hand)
    target_link_libraries(${target} ${scope} fcgrasp::hand)
    target_compile_definitions(${target} PRIVATE FCGRASP_WITH_HAND)
  endif()
  if(TARGET fcgrasp_bench_hand)
    target_link_libraries(${target} ${scope} fcgrasp_bench_hand)
  endif()
endforeach()

add_executable(fcgrasp main.cc pipeline_plugin.cc)
file(RELATIVE_PATH plugin_path ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${FCGRASP_PLUGIN_DIR}/fcgrasp_pipeline.so)
target_compile_definitions(fcgrasp PRIVATE FCGRASP_PLUGIN_RELATIVE_PATH="${plugin_path}")
target_link_libraries(fcgrasp PRIVATE fcgrasp_apps ${CMAKE_DL_LIBS})
if(TARGET fcgrasp_bench)
  target_link_libraries(fcgrasp PRIVATE fcgrasp_bench)
  target_compile_definitions(fcgrasp PRIVATE FCGRASP_WITH_BENCH)
endif()
# Only the libraries an object of the executable uses: PCL's are left to the plugin.
target_link_options(fcgrasp PRIVATE -Wl,--as-needed)
add_dependencies(fcgrasp fcgrasp_pipeline)
fcgrasp_warnings(fcgrasp)
install(TARGETS fcgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
