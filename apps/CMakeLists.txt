# The command-line tool's code, as a library so the tests can call it without a process.
add_library(fcgrasp_apps STATIC
  check_command.cc
  plan_command.cc
  progress.cc)
target_include_directories(fcgrasp_apps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fcgrasp_apps PUBLIC fcgrasp_cli fcgrasp::core fcgrasp::pcl)
fcgrasp_warnings(fcgrasp_apps)

add_executable(fcgrasp main.cc)
target_link_libraries(fcgrasp PRIVATE fcgrasp_apps fcgrasp_bench)
fcgrasp_warnings(fcgrasp)
install(TARGETS fcgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
