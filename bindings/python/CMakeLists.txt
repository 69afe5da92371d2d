# The Python module `cdpr`: a pure-Python package (cdpr/) around the native module cdpr._cdpr.
# In the build tree both land in ${CMAKE_BINARY_DIR}/python/cdpr, so PYTHONPATH=build/python is
# the one step to `import cdpr`; `cmake --install` puts them where /usr/bin/python3 looks
# (lib/python3.X/dist-packages under the prefix: /usr/local finds it by default).
set(CDPR_PYTHON_BUILD_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "")
set(CDPR_PYTHON_MODULE_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python3.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the cdpr Python package (relative to the prefix)")

# NO_EXTRAS: no LTO (the serial LTO link costs minutes on a shared 2-core machine, for a module
# whose work happens in the static libraries anyway).
pybind11_add_module(cdpr_python MODULE NO_EXTRAS
  module.cpp convert.cpp robot.cpp scenario.cpp loop.cpp run.cpp analysis.cpp kinematics.cpp catenary.cpp)
set_target_properties(cdpr_python PROPERTIES
  OUTPUT_NAME _cdpr
  LIBRARY_OUTPUT_DIRECTORY ${CDPR_PYTHON_BUILD_DIR}/cdpr)
target_link_libraries(cdpr_python PRIVATE cdpr::cdpr)
# cdpr.__version__, the same text as `cdpr --version` (the CMake project version).
target_compile_definitions(cdpr_python PRIVATE CDPR_VERSION="${PROJECT_VERSION}")
set_target_properties(cdpr_python PROPERTIES CXX_VISIBILITY_PRESET hidden)
cdpr_set_warnings(cdpr_python)

set(package_files __init__.py __init__.pyi _cdpr.pyi timeseries.py py.typed)
foreach(f ${package_files})
  configure_file(cdpr/${f} ${CDPR_PYTHON_BUILD_DIR}/cdpr/${f} COPYONLY)
  install(FILES cdpr/${f} DESTINATION ${CDPR_PYTHON_MODULE_INSTALL_DIR}/cdpr)
endforeach()
install(TARGETS cdpr_python LIBRARY DESTINATION ${CDPR_PYTHON_MODULE_INSTALL_DIR}/cdpr)
