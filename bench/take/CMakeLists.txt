# Whole-take refinement: CPU per frame and peak memory against the take's length.
add_executable(bench_take bench_take.cpp)
target_link_libraries(bench_take PRIVATE mvfit_take Threads::Threads)
target_include_directories(bench_take PRIVATE ${PROJECT_SOURCE_DIR}/tests)
