# Out-of-tree consumers of the installed library (pkg-config and CMake package).
if(MVFIT_SANITIZE)
  # The consumers are plain builds: they cannot load an instrumented library.
  mvfit_test_unavailable(consumers "MVFIT_SANITIZE: the consumers are plain builds")
  return()
endif()
add_test(NAME consumers
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_consumers.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(consumers PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
