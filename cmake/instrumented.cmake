# The one instrumented build: `cmake -S . -B build-asan -G Ninja -C cmake/instrumented.cmake`
# (dev.sh test and fuzz/run.sh configure it so). clang with AddressSanitizer +
# UndefinedBehaviorSanitizer and libFuzzer's coverage in every library, so that the same objects
# run the whole test suite (rostests included) and link the fuzz targets. -O2 without NDEBUG:
# Eigen's assertions check every index (CGAL's stay off, CMakeLists.txt says why); line tables
# for the sanitizers' stack traces.
set(CMAKE_C_COMPILER clang CACHE STRING "")
set(CMAKE_CXX_COMPILER clang++ CACHE STRING "")
set(CMAKE_BUILD_TYPE None CACHE STRING "")
set(CMAKE_C_FLAGS "-O2 -gline-tables-only" CACHE STRING "")
set(CMAKE_CXX_FLAGS "-O2 -gline-tables-only" CACHE STRING "")
set(FCGRASP_SANITIZE ON CACHE BOOL "")
set(FCGRASP_BUILD_FUZZERS ON CACHE BOOL "")
