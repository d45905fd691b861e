# The official .pkl model files (SMPL, SMPL-H, SMPL-X pickles) through the C API.
# The pickles (synthetic, with the official files' structure; stand-in chumpy and
# scipy classes) and the .npz of the same arrays are written by make_pickles.py
# in a ctest fixture, also used by tests/cli's `model convert` suite.
set(MVFIT_PKL_FIXTURES "${CMAKE_CURRENT_BINARY_DIR}/pickles")  # tests/cli reads it there too
add_test(NAME pkl_fixtures
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_pickles.py ${MVFIT_PKL_FIXTURES})
set_tests_properties(pkl_fixtures PROPERTIES FIXTURES_SETUP pkl_models TIMEOUT 120)

mvfit_add_test(test_pkl SOURCES test_pkl.c LIBS m ARGS ${MVFIT_PKL_FIXTURES})
set_tests_properties(test_pkl PROPERTIES FIXTURES_REQUIRED pkl_models)

# Mutated pickles: a model or an mvfit::Error, never a crash (white-box).
mvfit_add_test(test_pkl_fuzz SOURCES test_pkl_fuzz.cpp LIBS mvfit_model INTERNAL ARGS ${MVFIT_PKL_FIXTURES})
set_tests_properties(test_pkl_fuzz PROPERTIES FIXTURES_REQUIRED pkl_models)
