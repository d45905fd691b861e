# The argument sweep: every public C function with NULL, too-small buffers, NaN
# and out-of-range values (sweep.h); it fails when a function declared in
# include/mvfit/ has no entry.
file(GLOB _sweep_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.c")
mvfit_add_test(test_sweep SOURCES ${_sweep_sources} LIBS m)
