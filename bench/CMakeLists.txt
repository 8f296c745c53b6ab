
add_executable(fcgrasp_checker_timing checker_timing.cc)
target_link_libraries(fcgrasp_checker_timing PRIVATE fcgrasp::core)
fcgrasp_warnings(fcgrasp_checker_timing)

# `fcgrasp bench paper`: the paper's experiments, linked into the fcgrasp tool.
add_library(fcgrasp_bench STATIC frontend_bench.cc paper_bench.cc singleview_bench.cc
  depth_camera.cc finger_touch.cc mesh_ray_caster.cc primitive_meshes.cc)
target_include_directories(fcgrasp_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fcgrasp_bench PUBLIC fcgrasp_cli fcgrasp::pcl fcgrasp::core)
# CGAL's AABB tree (header-only) for the single-view bench's ray casting, in mesh_ray_caster.cc.
target_link_libraries(fcgrasp_bench PRIVATE CGAL::CGAL)
set_target_properties(fcgrasp_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
fcgrasp_warnings(fcgrasp_bench)

# `fcgrasp bench hand`: the hand library's bench, reached through the pipeline plugin
# (apps/pipeline.h) where this build has the hand library.
if(TARGET fcgrasp::hand)
  add_library(fcgrasp_bench_hand STATIC hand_bench.cc)
  target_link_libraries(fcgrasp_bench_hand PUBLIC fcgrasp_bench fcgrasp::hand)
  set_target_properties(fcgrasp_bench_hand PROPERTIES POSITION_INDEPENDENT_CODE ON)
  fcgrasp_warnings(fcgrasp_bench_hand)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(fcgrasp_micro_benchmarks micro_benchmarks.cc)
  target_link_libraries(fcgrasp_micro_benchmarks PRIVATE fcgrasp::core benchmark::benchmark)
  fcgrasp_warnings(fcgrasp_micro_benchmarks)
endif()
