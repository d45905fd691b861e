# Body model: forward LBS, Kinematics, Jacobians, and the numpy cross-check.
mvfit_add_test(test_forward SOURCES test_forward.cpp INTERNAL LIBS mvfit_model)
mvfit_add_test(test_jacobians SOURCES test_jacobians.cpp INTERNAL LIBS mvfit_model)
