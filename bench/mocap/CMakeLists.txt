# Realistic-motion accuracy benchmark: held-out CMU takes (data/mocap/heldout.npz)
# played on the embedded model, the Human3.6M-like rig, a detector whose hips and
# neck are not the layout's; fitted as the CLI does. Reuses bench/accuracy's rig,
# detector and metrics (bench_capture). docs/BENCHMARKS.md, "Realistic motion".
add_library(bench_mocap_lib STATIC takes.cpp detector_points.cpp captures.cpp runner.cpp)
target_link_libraries(bench_mocap_lib PUBLIC bench_capture mvfit_take mvfit_fit mvfit_camera mvfit_model)
target_include_directories(bench_mocap_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(bench_mocap main.cpp report.cpp diagnose.cpp)
target_link_libraries(bench_mocap PRIVATE bench_mocap_lib)
target_compile_definitions(bench_mocap PRIVATE MVFIT_MOCAP_DATA="${PROJECT_SOURCE_DIR}/data/mocap")
