file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cdpr/*.cpp)
add_executable(cdpr_cli ${app_sources})
set_target_properties(cdpr_cli PROPERTIES OUTPUT_NAME cdpr RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(cdpr_cli PRIVATE cdpr::cdpr CLI11::CLI11 nlohmann_json::nlohmann_json)
cdpr_set_warnings(cdpr_cli)
# With BUILD_SHARED_LIBS the installed tool finds the cdpr layers in the installed library folder.
file(RELATIVE_PATH cdpr_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(cdpr_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${cdpr_bin_to_lib}")
install(TARGETS cdpr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
