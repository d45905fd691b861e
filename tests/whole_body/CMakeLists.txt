# Models of other skeletons (SMPL-H, SMPL-X) through the C API. The model files
# (synthetic, with the official files' structure) are written by numpy in a
# ctest fixture.
set(_models "${CMAKE_CURRENT_BINARY_DIR}/models")
add_test(NAME whole_body_fixtures
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_models.py ${_models})
set_tests_properties(whole_body_fixtures PROPERTIES FIXTURES_SETUP whole_body_models TIMEOUT 120)

mvfit_add_test(test_whole_body SOURCES test_whole_body.c LIBS m ARGS ${_models})
set_tests_properties(test_whole_body PROPERTIES FIXTURES_REQUIRED whole_body_models)
