# Google Benchmark programs: bench/<name>_bench.cpp -> cdpr_<name>_bench.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(cdpr_${name} ${src})
  target_link_libraries(cdpr_${name} PRIVATE cdpr::cdpr benchmark::benchmark)
  # The benchmarks time the same header-only fixtures the tests check (stand-in robot, QP problems).
  target_include_directories(cdpr_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(cdpr_${name} PRIVATE CDPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cdpr_set_warnings(cdpr_${name})
endforeach()
