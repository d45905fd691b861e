# Triangulation speed: median microseconds per frame of 25 keypoints x 4 views,
# plain and robust, through the core and through the C API handle.
# Built by default, not a ctest test: run build/.../bench/triangulate/bench_triangulate.
add_executable(bench_triangulate bench_triangulate.cpp)
target_link_libraries(bench_triangulate PRIVATE mvfit_camera mvfit)
target_include_directories(bench_triangulate PRIVATE ${PROJECT_SOURCE_DIR}/tests)
