# Whole-take refinement: derivatives, the sparse Hessian, CHOLMOD and the
# block-banded Cholesky vs dense, accuracy on a noisy synthetic take, windows,
# gaps, bad input; learned keypoint offsets.
mvfit_add_test(test_take SOURCES test_take.cpp INTERNAL LIBS mvfit_cholmod_factor TIMEOUT 300)
mvfit_add_test(test_block_banded SOURCES test_block_banded.cpp INTERNAL LIBS mvfit_cholmod_factor TIMEOUT 120)
mvfit_add_test(test_take_capi SOURCES test_take_capi.c LIBS m TIMEOUT 300)
mvfit_add_test(test_take_offsets SOURCES test_take_offsets.cpp INTERNAL LIBS mvfit_take TIMEOUT 300)
