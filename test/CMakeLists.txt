find_package(GTest REQUIRED)

# Tests that read ../shared/data skip with a message when it is absent.
add_compile_definitions(FCGRASP_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
                        FCGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_library(fcgrasp_test_utilities STATIC test_utilities/closure_oracle.cc)
target_include_directories(fcgrasp_test_utilities PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fcgrasp_test_utilities PUBLIC fcgrasp::core GTest::gtest GTest::gmock)
fcgrasp_warnings(fcgrasp_test_utilities)

# One executable and one CTest test per test file; LABELS "slow" for the long ones.
function(fcgrasp_test file)
  cmake_parse_arguments(ARG "" "" "LIBS;LABELS" ${ARGN})
  get_filename_component(name ${file} NAME_WE)
  add_executable(${name} ${file})
  target_link_libraries(${name} PRIVATE fcgrasp_test_utilities ${ARG_LIBS} GTest::gtest_main)
  fcgrasp_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

fcgrasp_test(core/object_model_test.cc)
fcgrasp_test(core/friction_cone_test.cc)
fcgrasp_test(core/grasp_robustness_test.cc)
fcgrasp_test(core/wrench_basis_test.cc)
fcgrasp_test(core/candidate_kernel_test.cc)
fcgrasp_test(core/closure_test_test.cc LABELS slow)
fcgrasp_test(core/lp_closure_test_test.cc)
fcgrasp_test(core/synthesis_test.cc)
fcgrasp_test(core/builtin_objects_test.cc)
fcgrasp_test(core/exact_checker_test.cc)
fcgrasp_test(core/filtered_checker_test.cc)
fcgrasp_test(core/classic_closure_test_test.cc)
fcgrasp_test(core/cone_closure_test_test.cc)
fcgrasp_test(core/force_half_space_test.cc)
# The agreement runs (100,000 grasps at m = 3, 10,000 at m = 8) as one CTest test per object and
# m, so that `ctest -j2` shares them between the two cores; they are the longest tests, so their
# COST starts them first instead of leaving one of them alone at the end.
add_executable(checker_agreement_test core/checker_agreement_test.cc)
target_link_libraries(checker_agreement_test PRIVATE fcgrasp_test_utilities GTest::gtest_main)
fcgrasp_warnings(checker_agreement_test)
if(FCGRASP_SANITIZE)
  target_compile_definitions(checker_agreement_test PRIVATE FCGRASP_SANITIZED)  # a tenth
  target_compile_definitions(filtered_checker_test PRIVATE FCGRASP_SANITIZED)
endif()
foreach(m 3 8)
  foreach(object sphere box cylinder)
    add_test(NAME checker_agreement_m${m}_${object}
      COMMAND checker_agreement_test --gtest_filter=M${m}/*/${object})
    # Exactly one test must pass: a filter that matched nothing would pass with none.
    set_tests_properties(checker_agreement_m${m}_${object} PROPERTIES LABELS slow COST 1000
      PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test\\.")
  endforeach()
endforeach()
fcgrasp_test(cli/json_test.cc LIBS fcgrasp_cli)
fcgrasp_test(apps/plan_command_test.cc LIBS fcgrasp_pipeline_linked)
fcgrasp_test(apps/check_command_test.cc LIBS fcgrasp_pipeline_linked)
fcgrasp_test(bench/primitive_meshes_test.cc LIBS fcgrasp_bench)
fcgrasp_test(bench/finger_touch_test.cc LIBS fcgrasp_bench)
fcgrasp_test(bench/ideal_bounds_test.cc LIBS fcgrasp_bench)
fcgrasp_test(frontend/mesh_test.cc LIBS fcgrasp::pcl)
fcgrasp_test(frontend/export_test.cc LIBS fcgrasp::pcl)
fcgrasp_test(frontend/surface_test.cc LIBS fcgrasp::pcl)
fcgrasp_test(frontend/cloud_pipeline_test.cc LIBS fcgrasp::pcl)
fcgrasp_test(frontend/normal_confidence_test.cc LIBS fcgrasp::pcl)
fcgrasp_test(frontend/completion_test.cc LIBS fcgrasp::pcl)
# FitModel against pcl::SACSegmentation, which the front end itself no longer links.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree sample_consensus segmentation)
fcgrasp_test(frontend/ransac_fit_test.cc LIBS fcgrasp::pcl ${PCL_LIBRARIES})
target_include_directories(ransac_fit_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_include_directories(ransac_fit_test PRIVATE ${PROJECT_SOURCE_DIR}/pcl_frontend/src)
target_compile_definitions(ransac_fit_test PRIVATE ${PCL_DEFINITIONS})
if(FCGRASP_SANITIZE)
  # The reference pcl::SACSegmentation builds its model inside libpcl_segmentation (C++14: Eigen's
  # aligned operator new, which is malloc on glibc) and its destructor, inlined here in C++17,
  # frees it with the global delete: AddressSanitizer names the pair, not a fault of FitModel,
  # whose models are made and freed here (pcl::make_shared) and checked by every other test.
  set_tests_properties(ransac_fit_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=alloc_dealloc_mismatch=0")
endif()
if(TARGET fcgrasp::hand)
  fcgrasp_test(hand/hand_model_test.cc LIBS fcgrasp::hand)
  fcgrasp_test(hand/hand_placement_test.cc LIBS fcgrasp::hand)
  fcgrasp_test(hand/pre_grasp_test.cc LIBS fcgrasp::hand)
  fcgrasp_test(hand/reachability_test.cc LIBS fcgrasp::hand)
  fcgrasp_test(hand/hand_grasps_test.cc LIBS fcgrasp::hand)
  target_include_directories(hand_grasps_test PRIVATE ${PROJECT_SOURCE_DIR}/hand/src)
  fcgrasp_test(apps/plan_hand_test.cc LIBS fcgrasp_pipeline_linked fcgrasp::hand)
endif()
fcgrasp_test(frontend/shared_data_test.cc LIBS fcgrasp::pcl LABELS slow)
# Every committed fuzz input (seeds and the crashes found) through its fuzz target.
fcgrasp_test(fuzz/fuzz_regression_test.cc LIBS fcgrasp_fuzz_targets)
target_compile_definitions(fuzz_regression_test PRIVATE FCGRASP_FUZZ_DIR="${PROJECT_SOURCE_DIR}/fuzz")

# The real binary, as a user runs it.
add_test(NAME cli_test
  COMMAND ${CMAKE_COMMAND} -DFCGRASP=$<TARGET_FILE:fcgrasp> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli
          -DPLUGIN=$<TARGET_FILE:fcgrasp_pipeline> -DMUG=${PROJECT_SOURCE_DIR}/data/025_mug.ply
          -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_test.cmake)

# A program outside the project links the installed library with find_package(fcgrasp).
add_test(NAME install_test
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
          -DGENERATOR=${CMAKE_GENERATOR} -DC_COMPILER=${CMAKE_C_COMPILER}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_test PROPERTIES LABELS slow)

# package.xml is a valid catkin package manifest.
find_program(FCGRASP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME package_xml_test
  COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/package_xml_test.py
          ${PROJECT_SOURCE_DIR}/package.xml ${PROJECT_VERSION})

# The option lists of `fcgrasp VERB --help` and docs/cli.md agree (plan, check, the benches).
add_test(NAME cli_docs_test
  COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs_test.py
          $<TARGET_FILE:fcgrasp> ${PROJECT_SOURCE_DIR})

# Every example of README.md and docs/ runs as written: the fcgrasp command lines (a documented
# error must be the tool's own words), the Python blocks, the C++ blocks compiled against the
# public headers (doc_examples_test.py says which are not run and why). The normal build only.
if(NOT FCGRASP_SANITIZE AND FCGRASP_PYTHON)
  add_test(NAME doc_examples_test
    COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples_test.py
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(doc_examples_test PROPERTIES TIMEOUT 600)
endif()

# ./dev.sh demo's configuration (no tests, hand library or benchmarks) builds only what the demo
# runs, and the code that depends on those options compiles there. The normal build only.
if(NOT FCGRASP_SANITIZE)
  add_test(NAME demo_build_test
    COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/demo_build_test.py
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/demo_build ${CMAKE_CXX_COMPILER})
  set_tests_properties(demo_build_test PROPERTIES LABELS slow)
endif()

# No two top-level folders include each other's headers (apps/ and bench/ once did).
add_test(NAME layering_test
  COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py ${PROJECT_SOURCE_DIR})

# The API reference (the Doxyfile at the root): Doxygen over the public headers prints no warning,
# an undocumented public name among them, and no namespace or enum value lacks a doc comment. The
# HTML goes to test/api_reference/html in the build tree. Without doxygen (Debian's doxygen
# package, which dev.sh installs) the test fails saying so. The normal build only: the
# instrumented build has the same headers.
if(NOT FCGRASP_SANITIZE)
  find_program(FCGRASP_DOXYGEN doxygen)
  add_test(NAME api_reference
    COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/api_reference_test.py
            ${FCGRASP_DOXYGEN} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/api_reference)
  # ... and it fails on one: a scratch copy of the headers with an undocumented function.
  add_test(NAME api_reference_catches
    COMMAND ${FCGRASP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/api_reference_catches_test.py
            ${FCGRASP_DOXYGEN} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/api_reference_catches)
endif()

# `fcgrasp bench paper --quick`: every output is written and the JSON has the figures the
# benchmark issue asks for.
add_test(NAME bench_paper_quick
  COMMAND ${CMAKE_COMMAND} -DFCGRASP=$<TARGET_FILE:fcgrasp> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_quick
          -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench_quick_test.cmake)
add_test(NAME bench_frontend_quick
  COMMAND ${CMAKE_COMMAND} -DFCGRASP=$<TARGET_FILE:fcgrasp> -DDATA=${PROJECT_SOURCE_DIR}/../shared/data
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_frontend_quick
          -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench_frontend_quick_test.cmake)
set_tests_properties(bench_frontend_quick PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: no shared data")
add_test(NAME bench_singleview_quick
  COMMAND ${CMAKE_COMMAND} -DFCGRASP=$<TARGET_FILE:fcgrasp> -DDATA=${PROJECT_SOURCE_DIR}/../shared/data
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_singleview_quick
          -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench_singleview_quick_test.cmake)
set_tests_properties(bench_singleview_quick PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: no shared data")
if(TARGET fcgrasp::hand)
  # Seconds per object: the instrumented build runs the hand's code 25 to 37 times slower, where
  # the banana's first try, at 0.04 s here, would come after most of 1 s.
  if(FCGRASP_SANITIZE)
    set(bench_hand_seconds 10)
  else()
    set(bench_hand_seconds 1)
  endif()
  add_test(NAME bench_hand_quick
    COMMAND ${CMAKE_COMMAND} -DFCGRASP=$<TARGET_FILE:fcgrasp> -DDATA=${PROJECT_SOURCE_DIR}/../shared/data
            -DHAND=${PROJECT_SOURCE_DIR}/data/hands/allegro_left.urdf -DSECONDS=${bench_hand_seconds}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_hand_quick
            -P ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench_hand_quick_test.cmake)
  set_tests_properties(bench_hand_quick PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: no shared data")
endif()

# The Python module's tests (pytest, Debian's python3-pytest and python3-numpy), one CTest test
# per file, against the module in the build tree (build/python) and the tool beside it.
if(FCGRASP_PYTHON)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
    RESULT_VARIABLE FCGRASP_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
  if(FCGRASP_PYTEST_MISSING)
    message(FATAL_ERROR "the Python module's tests need numpy and pytest for ${Python3_EXECUTABLE} "
      "(Debian: apt-get install python3-numpy python3-pytest; ./dev.sh installs them), or "
      "-DFCGRASP_BUILD_PYTHON=OFF")
  endif()
  set(FCGRASP_PYTHON_TEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "FCGRASP_CLI=$<TARGET_FILE:fcgrasp>"
    "FCGRASP_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "FCGRASP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "FCGRASP_CMAKE=${CMAKE_COMMAND}"
    "PYTHONDONTWRITEBYTECODE=1")
  if(FCGRASP_SANITIZE)
    # python3 is not instrumented: the runtime comes first (ros/CMakeLists.txt says why), and
    # leak detection is off (the interpreter's at-exit leaks).
    list(APPEND FCGRASP_PYTHON_TEST_ENV "LD_PRELOAD=${FCGRASP_ASAN_RUNTIME}"
      "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set(FCGRASP_PYTHON_TESTS check errors install load plan stubs)
  # fcgrasp.Hand exists only where this build has the hand library (python/CMakeLists.txt): a
  # build without it registers no hand test, rather than one that passes by skipping.
  if(TARGET fcgrasp::hand)
    list(APPEND FCGRASP_PYTHON_TESTS hand)
  endif()
  foreach(name ${FCGRASP_PYTHON_TESTS})
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py
              --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_${name})
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${FCGRASP_PYTHON_TEST_ENV}"
      LABELS python)
  endforeach()
  # The installed module's test installs the whole build tree: after everything is built.
  set_tests_properties(python_install PROPERTIES LABELS "python;slow")
  # The module's benchmark runs (its figures are printed, not asserted).
  add_test(NAME python_bench_quick
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python/python_bench.py --quick
            --json ${CMAKE_CURRENT_BINARY_DIR}/python_bench_quick.json)
  set_tests_properties(python_bench_quick PROPERTIES ENVIRONMENT "${FCGRASP_PYTHON_TEST_ENV}"
    LABELS python PASS_REGULAR_EXPRESSION "binding overhead: mean")
endif()
