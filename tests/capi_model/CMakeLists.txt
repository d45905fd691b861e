# The model C API, black-box through libmvfit.so. Model files (valid and one
# per malformed case) are written by numpy in a ctest fixture.
set(_models "${CMAKE_CURRENT_BINARY_DIR}/models")
add_test(NAME capi_model_fixtures
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_models.py ${_models})
set_tests_properties(capi_model_fixtures PROPERTIES FIXTURES_SETUP capi_models TIMEOUT 120)

mvfit_add_test(test_capi_model SOURCES test_capi_model.c LIBS Threads::Threads m
  ARGS ${_models} ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(test_capi_model PROPERTIES FIXTURES_REQUIRED capi_models)
