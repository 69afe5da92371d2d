# libFuzzer targets of the YAML loaders (-DCDPR_BUILD_FUZZERS=ON with clang;
# scripts/configure-sanitizer-tree.sh sets up the folder that builds them beside the tests). Every
# cdpr layer is compiled with coverage instrumentation and ASan + UBSan, so that findings inside
# cdpr code are seen, not only crashes; the test programs link the same layers (the sanitizer
# runtime provides the coverage callbacks they call). Line tables come from the build type.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CDPR_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

set(CDPR_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
get_property(cdpr_fuzz_layers GLOBAL PROPERTY CDPR_LAYERS)
foreach(layer ${cdpr_fuzz_layers})
  target_compile_options(${layer} PRIVATE ${CDPR_FUZZ_FLAGS})
endforeach()

function(cdpr_add_fuzzer name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE cdpr::cdpr)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
                                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  # Relative robot paths of the scenario seeds resolve against the source tree's scenarios/.
  target_compile_definitions(${name} PRIVATE
    CDPR_FUZZ_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  cdpr_set_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

cdpr_add_fuzzer(robot_file_fuzz)
cdpr_add_fuzzer(scenario_file_fuzz)
