# Whole-take refinement: CPU per frame and peak memory against the take's length,
# on the held-out motion capture of bench/mocap (its captures and detector).
add_executable(bench_take bench_take.cpp)
target_link_libraries(bench_take PRIVATE bench_mocap_lib mvfit_cholmod_factor Threads::Threads)
target_compile_definitions(bench_take PRIVATE MVFIT_MOCAP_DATA="${PROJECT_SOURCE_DIR}/data/mocap")
