# Accuracy benchmark (issue 6): synthetic captures with ground truth from the
# embedded default body, the paper's Table 1 variants, speed, and the Pose2Sim demo.
# Built by default (scripts/test builds it, so it cannot rot); run by scripts/bench.
# The rigs, the detector model and the metrics are a library that bench/mocap reuses.
add_library(bench_capture STATIC capture.cpp metrics.cpp)
target_link_libraries(bench_capture PUBLIC mvfit_camera mvfit_model)
target_include_directories(bench_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB _bench_accuracy_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM _bench_accuracy_sources "${CMAKE_CURRENT_SOURCE_DIR}/capture.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/metrics.cpp")
add_executable(bench_accuracy ${_bench_accuracy_sources})
target_link_libraries(bench_accuracy PRIVATE bench_capture mvfit_fit mvfit_camera mvfit_model)
get_filename_component(_bench_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
target_compile_definitions(bench_accuracy PRIVATE MVFIT_BENCH_SHARED_DATA="${_bench_shared}")
