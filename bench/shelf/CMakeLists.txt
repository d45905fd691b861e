# Shelf benchmark (issue 11): real OpenPose detections with 3D ground truth,
# per-actor 13-joint error and PCP, triangulation vs fitted body vs offsets,
# and the Pose2Sim demo's per-keypoint reprojection. Black-box: it uses only
# the public C API (libmvfit), as `mvfit fit` does. Run by scripts/bench.
file(GLOB _bench_shelf_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(bench_shelf ${_bench_shelf_sources})
target_link_libraries(bench_shelf PRIVATE mvfit)
get_filename_component(_bench_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(bench_shelf PRIVATE MVFIT_BENCH_SHARED_DATA="${_bench_shared}")
