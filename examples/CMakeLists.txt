# A project that uses an installed cdpr, the way a user's would:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/cdpr/is/installed
cmake_minimum_required(VERSION 3.22)
project(cdpr_examples LANGUAGES C CXX)
find_package(cdpr 0.1 REQUIRED)
foreach(example 01_inspect_pose 02_simulate_scenario)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE cdpr::cdpr)
endforeach()
# Plain C99 through the C API's shared library (cdpr::c; pkg-config: cdpr-c).
add_executable(03_c_closed_loop 03_c_closed_loop.c)
set_target_properties(03_c_closed_loop PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(03_c_closed_loop PRIVATE cdpr::c m)
