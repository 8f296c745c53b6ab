# A tiny program outside the fcgrasp tree, linked against the installed library.
cmake_minimum_required(VERSION 3.16)
# C as well: PCL's CMake config (through VTK) needs MPI::MPI_C.
project(fcgrasp_consumer C CXX)
find_package(fcgrasp 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE fcgrasp::core fcgrasp::pcl)
