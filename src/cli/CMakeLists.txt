# The `mvfit` command-line tool. It uses only the public C API (include/mvfit),
# plus CLI11 for arguments and nlohmann_json for the JSON it writes and reads.
find_package(CLI11 REQUIRED)
file(GLOB MVFIT_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(mvfit-cli ${MVFIT_CLI_SOURCES})
set_target_properties(mvfit-cli PROPERTIES OUTPUT_NAME mvfit
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(mvfit-cli PRIVATE mvfit CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS mvfit-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
