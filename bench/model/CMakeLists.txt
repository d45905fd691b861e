# Load time and memory of the embedded default body (docs/model.md). Built by
# default, not a ctest test: run build/.../bench/model/bench_model.
add_executable(bench_model bench_model.c)
target_link_libraries(bench_model PRIVATE mvfit)
