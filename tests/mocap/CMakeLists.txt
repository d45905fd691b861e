# The mocap tool (tools/mocap: ASF/AMC parser, retargeting, mirror map, EM, the
# committed outputs; Python 3 + numpy) and the realistic-motion smoke test: on two
# held-out takes (40 frames each, noise-free), `mvfit fit`'s defaults (per-frame
# fits, then the take refinement) must bring the 24-joint MPJPE below 14.5 mm
# (13.3 when written, on the MakeHuman body with the layouts' detector offsets,
# which this synthetic detector does not share: it puts shoulders, elbows and
# knees at the model's joints) and below the per-frame fits' (15.3).
add_test(NAME test_mocap_tool
  COMMAND ${MVFIT_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/mocap/test_mocap.py ${PROJECT_SOURCE_DIR})
set_tests_properties(test_mocap_tool PROPERTIES TIMEOUT 300)
if(TARGET bench_mocap)
  add_test(NAME test_mocap_smoke
    COMMAND bench_mocap --quick --check-below 14.5 --out ${CMAKE_CURRENT_BINARY_DIR}/mocap_quick.md)
  set_tests_properties(test_mocap_smoke PROPERTIES TIMEOUT 300)
else()
  mvfit_test_unavailable(test_mocap_smoke "bench_mocap is not built (MVFIT_BUILD_BENCH is OFF)")
endif()
