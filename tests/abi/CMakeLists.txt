# Header test: every public header alone, as C11 and as C++17, strict warnings.
file(GLOB _headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/include/mvfit/*.h")
set(_hdr_srcs)
foreach(_h ${_headers})
  get_filename_component(_n "${_h}" NAME_WE)
  foreach(_lang c cpp)
    set(_src "${CMAKE_CURRENT_BINARY_DIR}/hdr_${_n}.${_lang}")
    file(WRITE "${_src}.in" "#include <mvfit/${_n}.h>\n#include <mvfit/${_n}.h>\nint mvfit_header_test_${_n}_${_lang}(void);\nint mvfit_header_test_${_n}_${_lang}(void) { return 0; }\n")
    configure_file("${_src}.in" "${_src}" COPYONLY)
    list(APPEND _hdr_srcs "${_src}")
  endforeach()
endforeach()
add_library(mvfit_header_test OBJECT ${_hdr_srcs})
target_include_directories(mvfit_header_test PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(mvfit_header_test PRIVATE -Wall -Wextra -pedantic -Werror
  $<$<COMPILE_LANGUAGE:C>:-std=c11> $<$<COMPILE_LANGUAGE:CXX>:-std=c++17>)
set_target_properties(mvfit_header_test PROPERTIES C_STANDARD 11 CXX_STANDARD 17 C_EXTENSIONS OFF CXX_EXTENSIONS OFF)
# The compile itself is the test; ctest re-runs it so a broken header fails ctest too.
add_test(NAME header_test
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target mvfit_header_test)
set_tests_properties(header_test PROPERTIES TIMEOUT 300)

# Symbol test: libmvfit.so exports only mvfit_ symbols.
add_test(NAME symbol_test
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:mvfit> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)

# The error model and versioning through the C API.
mvfit_add_test(test_error SOURCES test_error.c LIBS Threads::Threads)

# Every public function is called by a behaviour test (tests/sweep does not count).
add_test(NAME untested_functions
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/untested_functions.py ${PROJECT_SOURCE_DIR})
