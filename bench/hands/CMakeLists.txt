# Whole-body fitting: accuracy per part and CPU per frame with and without hands,
# on a synthetic capture of tests/whole_body/make_hands.py's SMPL-H (C API only).
add_executable(bench_hands bench_hands.c)
target_link_libraries(bench_hands PRIVATE mvfit m)
target_include_directories(bench_hands PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/whole_body)
