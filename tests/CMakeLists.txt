# Test suites. Each area keeps its suites in tests/<area>/CMakeLists.txt and
# registers them with mvfit_add_test(); this file adds every such folder.
find_package(cmocka REQUIRED)   # Debian's config gives variables only, no target
find_program(MVFIT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MVFIT_PYTHON3)
  find_program(MVFIT_PYTHON3 NAMES python3)
endif()

# Path to ../shared/data (real data). A test that needs an absent file fails
# when MVFIT_REQUIRE_SHARED_DATA=1 is in the environment (.ci/run sets it);
# otherwise it is skipped and its suite exits 77, which ctest reports as
# "Skipped" (tests/common/shared_data.h; the bindings write a marker file).
get_filename_component(_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(MVFIT_SHARED_DATA "${_shared}" CACHE PATH "The real test data (Pose2Sim demo, Shelf)")
set(MVFIT_TEST_SKIPPED 77)

# A suite that cannot be registered here (a missing test dependency, a tool or
# target switched off, a sanitizer build) is registered as a test that says why
# and is reported "Skipped", never left out silently. With
# MVFIT_REQUIRE_TEST_DEPS=ON (scripts/test, after installing every dependency)
# a missing DEPENDENCY is a configure error instead.
option(MVFIT_REQUIRE_TEST_DEPS "Fail the configure step when a test dependency is missing" OFF)
function(mvfit_test_unavailable name reason)
  cmake_parse_arguments(U "DEPENDENCY" "" "" ${ARGN})
  if(U_DEPENDENCY AND MVFIT_REQUIRE_TEST_DEPS)
    message(FATAL_ERROR "${name}: ${reason} (MVFIT_REQUIRE_TEST_DEPS is ON)")
  endif()
  message(STATUS "mvfit: ${name} not built: ${reason}; ctest reports it Skipped")
  add_test(NAME ${name} COMMAND sh -c "echo '${name} not built: ${reason}'; exit ${MVFIT_TEST_SKIPPED}")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE ${MVFIT_TEST_SKIPPED})
endfunction()

# mvfit_add_test(NAME SOURCES a.c b.cpp... [LIBS ...] [INTERNAL])
#  INTERNAL: link the C++ areas directly (white-box tests of the core);
#  otherwise link the shared library only (black-box tests of the C API).
function(mvfit_add_test name)
  cmake_parse_arguments(T "INTERNAL" "TIMEOUT" "SOURCES;LIBS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  if(T_INTERNAL)
    target_link_libraries(${name} PRIVATE ${T_LIBS} ${CMOCKA_LIBRARIES})
  else()
    target_link_libraries(${name} PRIVATE mvfit ${T_LIBS} ${CMOCKA_LIBRARIES})
  endif()
  target_compile_definitions(${name} PRIVATE
    MVFIT_SHARED_DATA="${MVFIT_SHARED_DATA}"
    MVFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MVFIT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} SKIP_RETURN_CODE ${MVFIT_TEST_SKIPPED})
endfunction()

mvfit_add_subfolders("${CMAKE_CURRENT_SOURCE_DIR}")
