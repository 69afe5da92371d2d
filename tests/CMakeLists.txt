find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (matrix comparison, seeded random robots, the example file paths).
file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
# The counting allocator replaces malloc for a whole program: only the programs that count get it.
set(allocation_counter ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
list(REMOVE_ITEM support_sources ${allocation_counter})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/support/paths.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paths.cpp @ONLY)
add_library(cdpr_test_support STATIC ${support_sources} ${CMAKE_CURRENT_BINARY_DIR}/generated/paths.cpp)
target_include_directories(cdpr_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cdpr_test_support PUBLIC cdpr::cdpr GTest::gtest GTest::gtest_main)

# One test program per layer: tests/<layer>/*_test.cpp.
function(cdpr_add_layer_tests layer)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(CDPR_SANITIZE)
    # The no-allocation tests count heap use by interposing malloc, which AddressSanitizer owns:
    # they run in the Release build only.
    list(FILTER sources EXCLUDE REGEX "allocation_test\\.cpp$")
  endif()
  if(NOT sources)
    return()
  endif()
  # A program with an allocation test counts heap allocations (support/allocation_counter.hpp).
  set(counting ${sources})
  list(FILTER counting INCLUDE REGEX "allocation_test\\.cpp$")
  if(counting)
    list(APPEND sources ${allocation_counter})
  endif()
  add_executable(cdpr_${layer}_tests ${sources})
  target_link_libraries(cdpr_${layer}_tests PRIVATE cdpr_test_support ${ARG_LIBS})
  # Every test file parses GoogleTest and Eigen (about a quarter of its compile time): once per
  # test program instead.
  target_precompile_headers(cdpr_${layer}_tests PRIVATE <gtest/gtest.h> <Eigen/Dense>)
  if(CDPR_TEST_SHORT_LOOPS)
    target_compile_definitions(cdpr_${layer}_tests PRIVATE CDPR_TEST_SHORT_LOOPS=1)
  endif()
  cdpr_set_warnings(cdpr_${layer}_tests)
  gtest_discover_tests(cdpr_${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endfunction()

# Every folder tests/<name>/ with *_test.cpp files is a test program, so that a new layer's tests
# are built and run without editing this list; qp and apps need the extra set-up below.
file(GLOB test_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder ${test_folders})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder} AND NOT folder MATCHES "^(qp|apps|support)$")
    cdpr_add_layer_tests(${folder})
  endif()
endforeach()

# The C API's tests link its shared library (tests/c), and its C example is built here too, against
# the build tree, for the test that compares its loop with `cdpr simulate` (tests/apps).
if(TARGET cdpr_c_tests)
  target_link_libraries(cdpr_c_tests PRIVATE cdpr_c)
  target_compile_definitions(cdpr_c_tests PRIVATE CDPR_VERSION_EXPECTED="${PROJECT_VERSION}")
endif()
enable_language(C)
add_executable(cdpr_c_example ${PROJECT_SOURCE_DIR}/examples/03_c_closed_loop.c)
set_target_properties(cdpr_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      C_EXTENSIONS OFF)
target_link_libraries(cdpr_c_example PRIVATE cdpr_c m)
target_compile_options(cdpr_c_example PRIVATE -Wall -Wextra -pedantic
                       $<$<BOOL:${CDPR_WARNINGS_AS_ERRORS}>:-Werror>)

# The QP tests cross-check against Ipopt (Debian coinor-libipopt-dev), for the tests only.
set(qp_test_libs "")
if(CDPR_TESTS_WITH_IPOPT)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
  set(qp_test_libs PkgConfig::IPOPT)
endif()
cdpr_add_layer_tests(qp LIBS ${qp_test_libs})
if(TARGET cdpr_qp_tests AND CDPR_TESTS_WITH_IPOPT)
  target_compile_definitions(cdpr_qp_tests PRIVATE CDPR_TESTS_WITH_IPOPT=1)
endif()

# End-to-end tests of the command-line tool.
if(CDPR_BUILD_APPS)
  cdpr_add_layer_tests(apps)
  if(TARGET cdpr_apps_tests)
    target_compile_definitions(cdpr_apps_tests PRIVATE CDPR_CLI_PATH="$<TARGET_FILE:cdpr_cli>"
                               CDPR_C_EXAMPLE_PATH="$<TARGET_FILE:cdpr_c_example>"
                               CDPR_VERSION_EXPECTED="${PROJECT_VERSION}")
    add_dependencies(cdpr_apps_tests cdpr_cli cdpr_c_example)
    if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
      target_compile_definitions(cdpr_apps_tests PRIVATE CDPR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
  endif()
endif()

# The figures and report of `cdpr compare` (python/cdpr_study), on synthetic study folders.
# Debian's /usr/bin/python3 is the interpreter that sees python3-matplotlib.
add_test(NAME cdpr_study_python
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(cdpr_study_python PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CDPR_PYTHON_SOURCE_DIR};MPLBACKEND=Agg"
  LABELS "python;slow" TIMEOUT 900)

# CASPR import against an independent reading of the XML (Python xml.etree + numpy).
if(CDPR_BUILD_APPS)
  add_test(NAME cdpr_caspr_crosscheck
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/caspr_crosscheck.py
                   $<TARGET_FILE:cdpr_cli> ${CMAKE_CURRENT_SOURCE_DIR}/io/data/caspr
                   ${CMAKE_CURRENT_BINARY_DIR}/caspr_crosscheck)
  set_tests_properties(cdpr_caspr_crosscheck PROPERTIES LABELS "io;python" TIMEOUT 120)
  # Every CSV cdpr writes is RFC 4180 (io/csv.hpp), and ladder names are unique: hostile scenario
  # file names through `cdpr ladder`, read back with Python's csv module.
  add_test(NAME cdpr_csv_quoting
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/csv_quoting_check.py
                   $<TARGET_FILE:cdpr_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/csv_quoting)
  set_tests_properties(cdpr_csv_quoting PROPERTIES LABELS "io;python" TIMEOUT 300)
endif()

# The replay page in a real browser: headless Chromium (Debian chromium) driven over the DevTools
# protocol by Node (Debian nodejs, no npm packages); see tests/browser/replay_page_test.py. It checks
# the page, not memory: "slow" keeps it out of the sanitizer pass.
if(CDPR_BUILD_APPS)
  find_program(CDPR_CHROMIUM NAMES chromium chromium-browser)
  find_program(CDPR_NODE NAMES node nodejs)
  if(NOT CDPR_CHROMIUM OR NOT CDPR_NODE)
    message(WARNING "chromium or node not found: the replay_page_browser test will fail "
                    "(scripts/install-deps.sh installs them)")
  endif()
  add_test(NAME replay_page_browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_page_test.py
                   $<TARGET_FILE:cdpr_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_page_browser)
  set_tests_properties(replay_page_browser PROPERTIES
    ENVIRONMENT "CDPR_CHROMIUM=${CDPR_CHROMIUM};CDPR_NODE=${CDPR_NODE};MPLBACKEND=Agg"
    LABELS "browser;slow" TIMEOUT 300)
  # The driver's cleanup against a stand-in browser slow to exit (no Chromium needed).
  add_test(NAME replay_driver_cleanup
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_driver_cleanup_test.py
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/replay_driver_cleanup)
  set_tests_properties(replay_driver_cleanup PROPERTIES
    ENVIRONMENT "CDPR_NODE=${CDPR_NODE}" LABELS "browser" TIMEOUT 180)
endif()

# The Python module `cdpr` (bindings/python): pytest cross-checks against the CLI, and the
# examples of examples/python run as they are. Debian's python3-pytest runs under /usr/bin/python3.
if(CDPR_BUILD_PYTHON AND CDPR_BUILD_APPS)
  set(python_env "PYTHONPATH=${CDPR_PYTHON_BUILD_DIR}:${CMAKE_CURRENT_SOURCE_DIR}/bindings/python"
                 "CDPR_CLI=$<TARGET_FILE:cdpr_cli>" "MPLBACKEND=Agg")
  add_test(NAME cdpr_python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/bindings/python)
  set_tests_properties(cdpr_python_module PROPERTIES ENVIRONMENT "${python_env}"
                       LABELS python TIMEOUT 300)
  file(GLOB python_examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/python/*.py)
  foreach(example ${python_examples})
    get_filename_component(example_name ${example} NAME_WE)
    add_test(NAME cdpr_python_example_${example_name} COMMAND ${Python3_EXECUTABLE} ${example}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(cdpr_python_example_${example_name} PROPERTIES
                         ENVIRONMENT "${python_env}" LABELS python TIMEOUT 120)
  endforeach()
endif()
