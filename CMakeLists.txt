cmake_minimum_required(VERSION 3.22)
project(cdpr VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Modelling, simulation and control of cable-driven parallel robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CDPR_BUILD_TESTS "Build the test suite" ON)
option(CDPR_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(CDPR_BUILD_APPS "Build the cdpr command-line tool" ON)
option(CDPR_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(CDPR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDPR_TESTS_WITH_IPOPT "Cross-check the QP solver against Ipopt in the tests" ON)
option(CDPR_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(CDPR_TEST_SHORT_LOOPS
       "Shorten the tests' long closed loops (sanitizer builds): same code paths, fewer checks" OFF)
# -march=native lets Eigen use AVX/AVX-512 (about 2x on the MPC's QP), but a build with it runs only
# on CPUs like the one that built it, and it changes Eigen's alignment of fixed-size types (an ABI
# change). So it is off by default: what is built and installed is portable. Turned on (for
# benchmarks, or an install that only this machine uses) it is a PUBLIC flag of cdpr::core, so
# everything that links cdpr, from this tree or from an install, is built with it too and the
# Eigen ABI stays consistent.
option(CDPR_NATIVE "Optimise for this machine's CPU (-march=native, propagated to users)" OFF)
# Shared layers link small programs much faster; the static default keeps `cdpr` self-contained.
option(BUILD_SHARED_LIBS "Build the cdpr layers as shared libraries" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CdprWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)  # CASPR model import (io layer, private)

# Where the study scripts live, so that `cdpr compare` finds them from the build tree and when
# installed. The installed location wins when it exists.
set(CDPR_PYTHON_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/python)
set(CDPR_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_FULL_DATADIR}/cdpr/python)

# One static library per layer; layers point one way:
#   core <- qp, trajectory <- model <- tension <- analysis <- control <- sim <- io <- campaign <- apps
function(cdpr_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT sources)
    set(empty ${CMAKE_CURRENT_BINARY_DIR}/generated/${name}_empty.cpp)
    file(WRITE ${empty} "// layer ${name} has no sources yet\n")
    set(sources ${empty})
  endif()
  add_library(cdpr_${name} ${sources})
  add_library(cdpr::${name} ALIAS cdpr_${name})
  # No <target>_EXPORTS define (cdpr has no export macros): the objects of a shared build are then
  # compiled exactly as those of a static one, and ccache serves one build from the other.
  # Installed, a shared layer finds the layers it needs beside itself.
  set_target_properties(cdpr_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON
                        DEFINE_SYMBOL "" INSTALL_RPATH "$ORIGIN")
  target_include_directories(cdpr_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(cdpr_${name} PUBLIC cxx_std_20)
  foreach(dep ${ARG_DEPS})
    target_link_libraries(cdpr_${name} PUBLIC cdpr_${dep})
  endforeach()
  target_link_libraries(cdpr_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  cdpr_set_warnings(cdpr_${name})
  set_property(GLOBAL APPEND PROPERTY CDPR_LAYERS cdpr_${name})
endfunction()

cdpr_add_layer(core PUBLIC_LIBS Eigen3::Eigen)
if(CDPR_NATIVE)
  # GCC 12 reports false -Wmaybe-uninitialized and -Warray-bounds inside avx512fintrin.h through
  # Eigen's masked packet loads (the masked lanes are never read).
  target_compile_options(cdpr_core PUBLIC -march=native
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds>)
endif()
cdpr_add_layer(qp DEPS core)
cdpr_add_layer(trajectory DEPS core)
cdpr_add_layer(model DEPS core)
cdpr_add_layer(tension DEPS model qp)
cdpr_add_layer(analysis DEPS tension trajectory PRIVATE_LIBS Threads::Threads)
cdpr_add_layer(control DEPS analysis trajectory)
cdpr_add_layer(sim DEPS control)
cdpr_add_layer(io DEPS sim PRIVATE_LIBS yaml-cpp nlohmann_json::nlohmann_json tinyxml2::tinyxml2)
target_compile_definitions(cdpr_io PRIVATE
  CDPR_PYTHON_SOURCE_DIR="${CDPR_PYTHON_SOURCE_DIR}"
  CDPR_PYTHON_INSTALL_DIR="${CDPR_PYTHON_INSTALL_DIR}")
# Campaigns sit above io: a run is a scenario read from a varied YAML tree (io) and run (io's
# run_scenario). The MPI driver is compiled in only when MPI is found (Debian: libopenmpi-dev).
option(CDPR_WITH_MPI "Build the MPI driver of cdpr campaign when MPI is found" ON)
if(CDPR_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
find_package(Threads REQUIRED)
if(MPI_CXX_FOUND)
  cdpr_add_layer(campaign DEPS io PRIVATE_LIBS MPI::MPI_CXX Threads::Threads)
  target_compile_definitions(cdpr_campaign PRIVATE CDPR_HAVE_MPI=1)
  set(CDPR_CONFIG_MPI "find_dependency(MPI COMPONENTS CXX)")
else()
  cdpr_add_layer(campaign DEPS io PRIVATE_LIBS Threads::Threads)
endif()

# The replay page (web/): three.js and its OrbitControls from Debian's libjs-three, inlined into
# one self-contained HTML template at build time and embedded in cdpr_io (see cmake/AssembleReplay.cmake).
set(CDPR_THREE_JS /usr/share/javascript/three/three.min.js CACHE FILEPATH
    "three.js, minified (Debian libjs-three)")
set(CDPR_ORBIT_CONTROLS_JS /usr/share/javascript/three/examples/js/controls/OrbitControls.js
    CACHE FILEPATH "three.js OrbitControls, UMD build (Debian libjs-three)")
foreach(js ${CDPR_THREE_JS} ${CDPR_ORBIT_CONTROLS_JS})
  if(NOT EXISTS ${js})
    message(FATAL_ERROR "${js} not found: install libjs-three (scripts/install-deps.sh)")
  endif()
endforeach()
set(CDPR_REPLAY_TEMPLATE ${CMAKE_CURRENT_BINARY_DIR}/generated/replay_template.html)
set(replay_template_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/replay_template.cpp)
add_custom_command(
  OUTPUT ${CDPR_REPLAY_TEMPLATE} ${replay_template_cpp}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DTHREE_JS=${CDPR_THREE_JS}
          -DORBIT_CONTROLS_JS=${CDPR_ORBIT_CONTROLS_JS} -DOUT_HTML=${CDPR_REPLAY_TEMPLATE}
          -DOUT_CPP=${replay_template_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/AssembleReplay.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/replay.html ${CMAKE_CURRENT_SOURCE_DIR}/web/replay.css
          ${CMAKE_CURRENT_SOURCE_DIR}/web/replay.js ${CDPR_THREE_JS} ${CDPR_ORBIT_CONTROLS_JS}
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/AssembleReplay.cmake
  COMMENT "Assembling the replay page (web/ + three.js)")
target_sources(cdpr_io PRIVATE ${replay_template_cpp})
set_source_files_properties(${replay_template_cpp} PROPERTIES OBJECT_DEPENDS ${CDPR_REPLAY_TEMPLATE})
target_include_directories(cdpr_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/io)

# The real-time runner and the robot simulator over UDP (`cdpr run`, `cdpr robot-sim`), above io.
cdpr_add_layer(runtime DEPS io PRIVATE_LIBS nlohmann_json::nlohmann_json)

add_library(cdpr_cdpr INTERFACE)
add_library(cdpr::cdpr ALIAS cdpr_cdpr)
set_target_properties(cdpr_cdpr PROPERTIES EXPORT_NAME cdpr)
target_link_libraries(cdpr_cdpr INTERFACE cdpr_campaign cdpr_runtime)

# The C API (include/cdpr/c/cdpr.h, docs/deployment.md): always one shared library, whatever
# BUILD_SHARED_LIBS, so a C host (ROS node, S-function, EtherCAT master) links one file. It exports
# only the cdpr_* functions (cmake/cdpr_c.map), so the C++ it contains cannot clash with a host's.
add_library(cdpr_c SHARED src/c/cdpr.cpp)
add_library(cdpr::c ALIAS cdpr_c)
set_target_properties(cdpr_c PROPERTIES EXPORT_NAME c DEFINE_SYMBOL "" INSTALL_RPATH "$ORIGIN"
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(cdpr_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cdpr_c PRIVATE cdpr_io)
target_link_options(cdpr_c PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/cdpr_c.map")
set_property(TARGET cdpr_c APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/cdpr_c.map)
target_compile_definitions(cdpr_c PRIVATE CDPR_VERSION="${PROJECT_VERSION}")
cdpr_set_warnings(cdpr_c)

if(CDPR_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps)
endif()
# The Python module `cdpr` (bindings/python), for Debian's /usr/bin/python3: on by default when
# pybind11 and the Python headers are found. Off under the sanitizers (a plain interpreter cannot
# load an ASan-instrumented module).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the cdpr module is built for")
set(cdpr_python_default OFF)
if(NOT CDPR_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(cdpr_python_default ON)
  endif()
endif()
option(CDPR_BUILD_PYTHON "Build the cdpr Python module (needs pybind11-dev and python3-dev)"
       ${cdpr_python_default})
if(CDPR_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()

if(CDPR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDPR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(CDPR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Install and export, so another CMake project can `find_package(cdpr)`.
include(CMakePackageConfigHelpers)
get_property(cdpr_layers GLOBAL PROPERTY CDPR_LAYERS)
install(TARGETS ${cdpr_layers} cdpr_cdpr cdpr_c EXPORT cdprTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cdpr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY python/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cdpr/python
        PATTERN "__pycache__" EXCLUDE)
install(EXPORT cdprTargets NAMESPACE cdpr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
configure_package_config_file(cmake/cdprConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cdprConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cdprConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cdprConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cdprConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
# pkg-config for C hosts: `pkg-config --cflags --libs cdpr-c` (the C API's shared library).
# Relocatable: the prefix is found from the .pc file's own folder (`cmake --install --prefix` works).
file(RELATIVE_PATH cdpr_pc_to_prefix ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/cdpr-c.pc.in ${CMAKE_CURRENT_BINARY_DIR}/cdpr-c.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cdpr-c.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
