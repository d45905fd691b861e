# Test suites. Each area keeps its suites in tests/<area>/CMakeLists.txt and
# registers them with mvfit_add_test(); this file adds every such folder.
find_package(cmocka REQUIRED)   # Debian's config gives variables only, no target
find_program(MVFIT_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT MVFIT_PYTHON3)
  find_program(MVFIT_PYTHON3 NAMES python3)
endif()

# Path to ../shared/data (real data; tests skip with a message when absent).
get_filename_component(MVFIT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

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
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
endfunction()

mvfit_add_subfolders("${CMAKE_CURRENT_SOURCE_DIR}")
