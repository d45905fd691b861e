# Whole-take refinement: derivatives, the sparse Hessian, CHOLMOD vs dense,
# accuracy on a noisy synthetic take, windows, gaps, bad input.
mvfit_add_test(test_take SOURCES test_take.cpp INTERNAL LIBS mvfit_take TIMEOUT 300)
