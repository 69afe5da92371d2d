# A project that uses an installed cdpr, the way a user's would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/cdpr/is/installed
cmake_minimum_required(VERSION 3.22)
project(cdpr_examples LANGUAGES CXX)
find_package(cdpr 0.1 REQUIRED)
foreach(example 01_inspect_pose 02_simulate_scenario)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE cdpr::cdpr)
endforeach()
