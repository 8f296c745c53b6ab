# fcgrasp_cli: the command-line helpers that the fcgrasp tool (apps/) and the benchmarks (bench/)
# share: argument parsing, output files, JSON. Neither folder includes the other's headers.
# Only the tool's build needs nlohmann-json (a catkin workspace builds no tool: CMakeLists.txt).
find_package(nlohmann_json 3.9 REQUIRED)  # 3.9: ordered_json
# CLI11 (Debian's libcli11-dev), the verbs' option parser: only option_table.cc includes it.
find_package(CLI11 2.1 REQUIRED CONFIG)
add_library(fcgrasp_cli STATIC json.cc option_table.cc)
target_include_directories(fcgrasp_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(fcgrasp_cli PUBLIC cxx_std_17)
target_link_libraries(fcgrasp_cli PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE CLI11::CLI11)
set_target_properties(fcgrasp_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
fcgrasp_warnings(fcgrasp_cli)
