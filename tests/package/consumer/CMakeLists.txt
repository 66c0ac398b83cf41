# A project outside the i2a tree that finds an installed i2a and uses it.
cmake_minimum_required(VERSION 3.22)
project(i2a_consumer CXX)
find_package(i2a 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE i2a::middleware i2a::planner_gateway)
