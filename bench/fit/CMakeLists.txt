# Fitting speed: frames per second per core, cold and warm, and where the time goes.
add_executable(bench_fit bench_fit.cpp parts.cpp)
target_link_libraries(bench_fit PRIVATE mvfit_fit)
target_include_directories(bench_fit PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_fit PRIVATE Threads::Threads)
