# Mutation fuzzing of every file reader of the C API (black-box, libmvfit.so):
# one suite per reader family, shared mutations and seed writers in fuzz.cpp.
# Deterministic (fixed seeds); each suite runs in seconds in a Release build. In
# the MVFIT_SANITIZE build they are also AddressSanitizer / UBSan / leak runs.
add_library(mvfit_fuzz_util STATIC fuzz.cpp)
target_include_directories(mvfit_fuzz_util PRIVATE ${CMOCKA_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(mvfit_fuzz_util PUBLIC mvfit ZLIB::ZLIB)
mvfit_add_test(test_fuzz_model SOURCES test_fuzz_model.cpp LIBS mvfit_fuzz_util TIMEOUT 300
  ARGS ${PROJECT_BINARY_DIR}/tests/pkl/pickles)  # tests/pkl's fixture writes them there
set_tests_properties(test_fuzz_model PROPERTIES FIXTURES_REQUIRED pkl_models)
foreach(_family calib keypoints truth)
  mvfit_add_test(test_fuzz_${_family} SOURCES test_fuzz_${_family}.cpp LIBS mvfit_fuzz_util TIMEOUT 300)
endforeach()
