# A program of your own that links the installed fcgrasp: configure with
#   cmake -S examples/cpp -B /tmp/example -DCMAKE_PREFIX_PATH=PREFIX
# where PREFIX is where `cmake --install build --prefix PREFIX` put fcgrasp. CI builds and runs
# it against such a prefix (test/install/run_install_test.cmake).
cmake_minimum_required(VERSION 3.16)
# C as well: PCL's CMake config (through VTK) needs MPI::MPI_C.
project(fcgrasp_example C CXX)
find_package(fcgrasp 0.1 REQUIRED)
add_executable(plan_file plan_file.cc)
target_link_libraries(plan_file PRIVATE fcgrasp::core fcgrasp::pcl)
