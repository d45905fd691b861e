mvfit_add_test(test_calib SOURCES test_calib.cpp INTERNAL LIBS mvfit_camera)
