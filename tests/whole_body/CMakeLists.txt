# Models of other skeletons (SMPL-H, SMPL-X) through the C API. The model files
# (synthetic, with the official files' structure) are written by numpy in a
# ctest fixture.
set(_models "${CMAKE_CURRENT_BINARY_DIR}/models")
add_test(NAME whole_body_fixtures
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_models.py ${_models})
set_tests_properties(whole_body_fixtures PROPERTIES FIXTURES_SETUP whole_body_models TIMEOUT 120)

mvfit_add_test(test_whole_body SOURCES test_whole_body.c LIBS m ARGS ${_models})
set_tests_properties(test_whole_body PROPERTIES FIXTURES_REQUIRED whole_body_models)

# A human-shaped SMPL-H: the default body (exported by the CLI) with finger
# joints and fingertips added by make_hands.py; fitted from 2D through the C API.
set(_hands "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME whole_body_default_export
  COMMAND $<TARGET_FILE:mvfit-cli> model export --out ${_hands}/default.npz --force)
set_tests_properties(whole_body_default_export PROPERTIES FIXTURES_SETUP whole_body_default TIMEOUT 120)
add_test(NAME whole_body_hands_fixture
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_hands.py ${_hands}/default.npz ${_hands}/smplh_hands.npz)
set_tests_properties(whole_body_hands_fixture PROPERTIES FIXTURES_REQUIRED whole_body_default
  FIXTURES_SETUP whole_body_hands TIMEOUT 120)
# The same body as SMPL-X (jaw and eyes added), for tests/cli's whole-body run.
add_test(NAME whole_body_smplx_fixture
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_hands.py ${_hands}/default.npz ${_hands}/smplx_hands.npz --smplx)
set_tests_properties(whole_body_smplx_fixture PROPERTIES FIXTURES_REQUIRED whole_body_default
  FIXTURES_SETUP whole_body_hands TIMEOUT 120)
mvfit_add_test(test_whole_body_hands SOURCES test_whole_body_hands.c LIBS m ARGS ${_hands})
set_tests_properties(test_whole_body_hands PROPERTIES FIXTURES_REQUIRED whole_body_hands)
# The same with a face (70 landmarks, jaw-skinned lower face, 10 expression directions).
add_test(NAME whole_body_face_fixture
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_hands.py ${_hands}/default.npz ${_hands}/smplx_face.npz --smplx --face)
set_tests_properties(whole_body_face_fixture PROPERTIES FIXTURES_REQUIRED whole_body_default
  FIXTURES_SETUP whole_body_face TIMEOUT 120)
# ... and with SMPL-X's own face embedding (triangle landmarks, no face_* names).
add_test(NAME whole_body_face_official_fixture
  COMMAND ${MVFIT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/make_hands.py ${_hands}/default.npz ${_hands}/smplx_face_official.npz --smplx --face --official)
set_tests_properties(whole_body_face_official_fixture PROPERTIES FIXTURES_REQUIRED whole_body_default
  FIXTURES_SETUP whole_body_face TIMEOUT 120)
mvfit_add_test(test_whole_body_face SOURCES test_whole_body_face.c LIBS m ARGS ${_hands})
set_tests_properties(test_whole_body_face PROPERTIES FIXTURES_REQUIRED whole_body_face)
