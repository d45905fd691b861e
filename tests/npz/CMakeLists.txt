# npz reader/writer and model validation (white-box, links mvfit_model only).
set(_fix "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set(_out "${CMAKE_CURRENT_BINARY_DIR}/written")
add_test(NAME npz_fixtures
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_npz_fixtures.py ${_fix})
set_tests_properties(npz_fixtures PROPERTIES FIXTURES_SETUP npz_fixtures TIMEOUT 120)

mvfit_add_test(test_npz SOURCES test_npz.cpp test_model_npz.cpp test_model_landmarks.cpp
  LIBS mvfit_model INTERNAL ARGS ${_fix} ${_out})
set_tests_properties(test_npz PROPERTIES FIXTURES_REQUIRED npz_fixtures FIXTURES_SETUP npz_written)

# numpy reads what mvfit writes.
add_test(NAME npz_numpy_reads_ours
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_written.py ${_out}/written_model.npz)
set_tests_properties(npz_numpy_reads_ours PROPERTIES FIXTURES_REQUIRED npz_written TIMEOUT 120)
