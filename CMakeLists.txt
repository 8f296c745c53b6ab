cmake_minimum_required(VERSION 3.16)
# C as well as CXX: PCL's VTK dependency needs MPI::MPI_C once the PCL front end is built.
project(fcgrasp VERSION 0.1.0 LANGUAGES C CXX)

# In a catkin workspace (catkin_make, catkin_toplevel) a ROS user builds the nodelet, the node
# and the messages with the libraries under them; the tool, the benchmarks and the test suite are
# this project's own build's, and can be asked for there with these options.
if(CATKIN_TOPLEVEL)
  set(FCGRASP_STANDALONE OFF)
else()
  set(FCGRASP_STANDALONE ON)
endif()
option(FCGRASP_BUILD_TESTS "Build the GoogleTest suites and the install test" ${FCGRASP_STANDALONE})
option(FCGRASP_BUILD_TOOLS "Build the fcgrasp tool and the benchmarks" ${FCGRASP_STANDALONE})
option(FCGRASP_BUILD_HAND "Build the hand library (hand/: urdfdom, KDL, FCL): plan --hand, the nodelet's hands" ON)
option(FCGRASP_BUILD_BENCH "Build the benchmarks, fcgrasp bench (with FCGRASP_BUILD_TOOLS)" ON)
option(FCGRASP_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(FCGRASP_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FCGRASP_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only; implies the sanitizers)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Sanitizers on every target of the project (not on the Debian libraries: PCL, CGAL's GMP, ROS
# stay uninstrumented). UBSan stops at the first report (-fno-sanitize-recover), so a test that
# triggers undefined behaviour fails instead of printing and passing. gcc and clang both work;
# the fuzzers need clang. Running instrumented code inside an uninstrumented program (a nodelet
# in Debian's nodelet manager, rostests started by Python) needs the ASan runtime preloaded:
# ros/CMakeLists.txt does that for the rostests.
if(FCGRASP_SANITIZE OR FCGRASP_BUILD_FUZZERS)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  set(FCGRASP_SANITIZER_LINK_OPTIONS -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # clang links its ASan runtime statically into each executable by default, and a program
    # with its own copy refuses to start under the shared runtime that the rostests preload
    # ("incompatible ASan runtimes"). So every executable takes the shared runtime, as with gcc,
    # found through an rpath to clang's runtime directory; all but the fuzzers (a target with
    # the property FCGRASP_STATIC_ASAN), whose libFuzzer puts libstdc++ before that runtime
    # ("ASan runtime does not come first"), and which no rostest starts.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-runtime-dir
      OUTPUT_VARIABLE FCGRASP_CLANG_RUNTIME_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND FCGRASP_SANITIZER_LINK_OPTIONS
      "$<$<NOT:$<BOOL:$<TARGET_PROPERTY:FCGRASP_STATIC_ASAN>>>:-shared-libasan>"
      "-Wl,-rpath,${FCGRASP_CLANG_RUNTIME_DIR}")
  endif()
  add_link_options(${FCGRASP_SANITIZER_LINK_OPTIONS})
  # The shared ASan runtime, preloaded into the uninstrumented programs that load our
  # instrumented code: Debian's nodelet manager (the rostests) and python3 (the module's tests).
  # gcc's libasan.so, or clang's shared runtime (every executable of a clang build links it too).
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(FCGRASP_ASAN_RUNTIME ${FCGRASP_CLANG_RUNTIME_DIR}/libclang_rt.asan-x86_64.so)
  else()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
      OUTPUT_VARIABLE FCGRASP_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  if(NOT EXISTS ${FCGRASP_ASAN_RUNTIME})
    message(FATAL_ERROR "the shared ASan runtime is not at '${FCGRASP_ASAN_RUNTIME}'")
  endif()
  # These builds keep assertions (no NDEBUG: Eigen checks every index), but not CGAL's: its QP
  # solver re-checks its invariants at every pivot, which made the exact checker 5x slower.
  add_compile_definitions(CGAL_NDEBUG)
endif()
if(FCGRASP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FCGRASP_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
      "configure with -C cmake/instrumented.cmake (dev.sh test and fuzz/run.sh do)")
  endif()
  # Coverage feedback for libFuzzer in every library the fuzzers link; the fuzzers themselves
  # link -fsanitize=fuzzer (libFuzzer's main).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# Before any find_package(CGAL): CGAL's config switches BUILD_TESTING off.
include(CTest)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
# Google Highway (Debian's libhwy-dev): the candidate kernels' run-time SIMD dispatch.
find_package(hwy 1.0 REQUIRED CONFIG)

# Warnings stay PRIVATE to our own targets.
function(fcgrasp_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wnon-virtual-dtor)
  if((FCGRASP_SANITIZE OR FCGRASP_BUILD_FUZZERS) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # gcc's sanitizer instrumentation makes -Wmaybe-uninitialized report libstdc++'s own code
    # (std::function inside <regex>): false positives, fatal under -Werror.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(FCGRASP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

add_subdirectory(core)
if(FCGRASP_SANITIZE OR FCGRASP_BUILD_FUZZERS)
  # Whatever links an instrumented library (the install test's consumer) needs the sanitizer
  # runtimes, and must be compiled with them as well: under __SANITIZE_ADDRESS__ Eigen stops
  # trusting malloc's alignment and offsets its heap blocks, so a matrix allocated in our code and
  # freed in uninstrumented code is a bad free (ASan found it in the install test). Exported.
  target_compile_options(fcgrasp_core INTERFACE -fsanitize=address,undefined)
  target_link_options(fcgrasp_core INTERFACE ${FCGRASP_SANITIZER_LINK_OPTIONS})
endif()
add_subdirectory(pcl_frontend)
# The hand library (hand/): urdfdom, KDL and FCL, from Debian; the nodelet plans for a hand too
# (~hand_description), so a catkin workspace builds it as well.
# ./dev.sh demo builds neither the hand nor the benchmarks: what it runs, sooner.
if(FCGRASP_BUILD_HAND)
  add_subdirectory(hand)
endif()
if(FCGRASP_BUILD_TOOLS)
  add_subdirectory(cli)
  if(FCGRASP_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  add_subdirectory(apps)
endif()

# Debian's Python modules (ROS's, pybind11's, numpy, pytest) are those of /usr/bin/python3; a
# pyenv python3 first on PATH lacks them (catkin_pkg: ROS1_ON_DEBIAN.md), so that one is the
# default of both the module and the ROS tools.
if(EXISTS /usr/bin/python3)
  if(NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python of the module and ROS tools")
  endif()
  if(NOT PYTHON_EXECUTABLE)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for ROS tools")
  endif()
endif()

# The Python module (python/): built when pybind11 and the Python headers are there (AUTO),
# always (ON) or never (OFF).
# A catkin workspace builds what a ROS user loads, not the module (as not the tool).
if(CATKIN_TOPLEVEL)
  set(FCGRASP_PYTHON_DEFAULT OFF)
else()
  set(FCGRASP_PYTHON_DEFAULT AUTO)
endif()
set(FCGRASP_BUILD_PYTHON ${FCGRASP_PYTHON_DEFAULT} CACHE STRING
  "Build the Python module: AUTO, ON or OFF")
set_property(CACHE FCGRASP_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(NOT FCGRASP_BUILD_PYTHON STREQUAL "OFF")
  if(FCGRASP_BUILD_PYTHON STREQUAL "ON")
    set(FCGRASP_PYTHON_REQUIRED REQUIRED)
  endif()
  # Python3 first, so that pybind11 uses CMake's FindPython and this interpreter.
  find_package(Python3 3.7 ${FCGRASP_PYTHON_REQUIRED} COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG ${FCGRASP_PYTHON_REQUIRED})
  endif()
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(FCGRASP_PYTHON ON)
  add_subdirectory(python)
else()
  set(FCGRASP_PYTHON OFF)
  message(STATUS "fcgrasp: Python module not built (FCGRASP_BUILD_PYTHON=${FCGRASP_BUILD_PYTHON}, "
    "Python3 found: ${Python3_FOUND}, pybind11 found: ${pybind11_FOUND})")
endif()

if(BUILD_TESTING AND FCGRASP_BUILD_TESTS AND NOT (FCGRASP_BUILD_TOOLS AND FCGRASP_BUILD_BENCH))
  message(FATAL_ERROR "FCGRASP_BUILD_TESTS=ON needs FCGRASP_BUILD_TOOLS=ON and "
    "FCGRASP_BUILD_BENCH=ON (the tests run the tool and its benchmarks)")
endif()
if(FCGRASP_BUILD_FUZZERS OR (BUILD_TESTING AND FCGRASP_BUILD_TESTS))
  add_subdirectory(fuzz)
endif()
if(BUILD_TESTING AND FCGRASP_BUILD_TESTS)
  add_subdirectory(test)
endif()

# The ROS 1 nodelet (ros/): built when catkin and Debian's ROS packages are there (AUTO), always
# (ON) or never (OFF). It comes after the other targets because catkin_package() sends the
# targets defined after it to the devel space (build/devel/lib/fcgrasp).
set(FCGRASP_BUILD_ROS AUTO CACHE STRING "Build the ROS 1 nodelet: AUTO, ON or OFF")
set(FCGRASP_ROS_COMPONENTS roscpp nodelet pluginlib sensor_msgs geometry_msgs std_msgs
  visualization_msgs message_generation dynamic_reconfigure tf2_ros tf2_eigen)
# The nodelet plans for a hand too (~hand_description): no nodelet without the hand library.
if(FCGRASP_BUILD_ROS STREQUAL "ON" AND NOT FCGRASP_BUILD_HAND)
  message(FATAL_ERROR "FCGRASP_BUILD_ROS=ON needs FCGRASP_BUILD_HAND=ON (the nodelet's hands)")
elseif(FCGRASP_BUILD_ROS STREQUAL "ON")
  find_package(catkin REQUIRED COMPONENTS ${FCGRASP_ROS_COMPONENTS})
elseif(FCGRASP_BUILD_ROS STREQUAL "AUTO" AND FCGRASP_BUILD_HAND)
  find_package(catkin QUIET COMPONENTS ${FCGRASP_ROS_COMPONENTS})
endif()
if(catkin_FOUND)
  add_message_files(DIRECTORY ros/msg FILES GraspContact.msg ForceClosureGrasp.msg
    ForceClosureGraspArray.msg)
  add_service_files(DIRECTORY ros/srv FILES PlanForceClosureGrasps.srv)
  generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)
  generate_dynamic_reconfigure_options(ros/cfg/Planner.cfg)
  catkin_package(CATKIN_DEPENDS message_runtime roscpp nodelet pluginlib sensor_msgs
    geometry_msgs std_msgs visualization_msgs dynamic_reconfigure tf2_ros tf2_eigen)
  add_subdirectory(ros)
else()
  message(STATUS "fcgrasp: ROS 1 nodelet not built (FCGRASP_BUILD_ROS=${FCGRASP_BUILD_ROS}, "
    "FCGRASP_BUILD_HAND=${FCGRASP_BUILD_HAND}, catkin found: ${catkin_FOUND})")
endif()

# find_package(fcgrasp) support.
include(CMakePackageConfigHelpers)
set(FCGRASP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fcgrasp)
install(EXPORT fcgraspTargets NAMESPACE fcgrasp:: DESTINATION ${FCGRASP_CMAKE_DIR})
configure_package_config_file(cmake/fcgraspConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/fcgraspConfig.cmake INSTALL_DESTINATION ${FCGRASP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fcgraspConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fcgraspConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/fcgraspConfigVersion.cmake DESTINATION ${FCGRASP_CMAKE_DIR})
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/fcgrasp)
