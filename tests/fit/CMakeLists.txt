# Fitting: derivatives, priors, accuracy on synthetic ground truth, C API.
mvfit_add_test(test_fit_derivatives SOURCES test_fit_derivatives.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_face_derivatives SOURCES test_face_derivatives.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_dense_solver SOURCES test_dense_solver.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_lm_presolve SOURCES test_lm_presolve.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_part_energy SOURCES test_part_energy.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_learned_prior SOURCES test_learned_prior.cpp INTERNAL LIBS mvfit_fit)
mvfit_add_test(test_fit_accuracy SOURCES test_fit_accuracy.cpp INTERNAL LIBS mvfit_fit TIMEOUT 300)
# Black-box through libmvfit.so; mvfit_model only for io::write_npz (the GMM file).
mvfit_add_test(test_fit_capi SOURCES test_fit_capi.cpp LIBS mvfit_model Threads::Threads TIMEOUT 300)
mvfit_add_test(test_ipopt_clock SOURCES test_ipopt_clock.c LIBS ${CMAKE_DL_LIBS})
# What each option does (the LM pre-solve off where it would hide the option).
mvfit_add_test(test_fit_options SOURCES test_fit_options.cpp TIMEOUT 300)
mvfit_add_test(test_pose_wrap SOURCES test_pose_wrap.cpp INTERNAL LIBS mvfit_fit TIMEOUT 300)
