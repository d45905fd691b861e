# Micro-benchmark of Kinematics::evaluate (joints + landmarks, with/without Jacobians).
# Built by default, not a ctest test: run build/.../bench/kinematics/bench_kinematics.
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE mvfit_model)
# Reuses the deterministic test model generator.
target_include_directories(bench_kinematics PRIVATE ${PROJECT_SOURCE_DIR}/tests)
