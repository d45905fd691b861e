mvfit_add_test(test_camera_core SOURCES test_camera_core.cpp INTERNAL LIBS mvfit_camera)
mvfit_add_test(test_camera_capi SOURCES test_camera_capi.c LIBS m)
