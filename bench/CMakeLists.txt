# Benchmarks: built by scripts/test (so they cannot rot), run by scripts/bench.
# Each area keeps its benchmark in bench/<name>/CMakeLists.txt.
file(GLOB _mvfit_bench_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _mvfit_bench_dirs)
foreach(_d ${_mvfit_bench_dirs})
  if(IS_DIRECTORY "${_d}" AND EXISTS "${_d}/CMakeLists.txt")
    add_subdirectory("${_d}")
  endif()
endforeach()
