# fcgrasp_cli: the command-line helpers that the fcgrasp tool (apps/) and the benchmarks (bench/)
# share: argument parsing, output files, JSON. Neither folder includes the other's headers.
# Only the tool's build needs nlohmann-json (a catkin workspace builds no tool: CMakeLists.txt).
find_package(nlohmann_json 3.9 REQUIRED)  # 3.9: ordered_json
add_library(fcgrasp_cli STATIC json.cc)
target_include_directories(fcgrasp_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(fcgrasp_cli PUBLIC cxx_std_17)
target_link_libraries(fcgrasp_cli PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen)
set_target_properties(fcgrasp_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
fcgrasp_warnings(fcgrasp_cli)
