# A tiny program outside the fcgrasp tree, linked against the installed library.
cmake_minimum_required(VERSION 3.16)
project(fcgrasp_consumer CXX)
find_package(fcgrasp 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE fcgrasp::core)
