# Benchmarks: built by scripts/test (so they cannot rot), run by scripts/bench.
# Each area keeps its benchmark in bench/<name>/CMakeLists.txt.
mvfit_add_subfolders("${CMAKE_CURRENT_SOURCE_DIR}")
