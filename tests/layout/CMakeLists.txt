# Keypoint layouts: the core (built-ins, validation, resolution against models)
# and the C API (built-ins, custom layouts and their errors).
mvfit_add_test(test_layout_core SOURCES test_layout_core.cpp INTERNAL
               LIBS mvfit_camera mvfit_model)
mvfit_add_test(test_layout_capi SOURCES test_layout_capi.c)
mvfit_add_test(test_layout_whole SOURCES test_layout_whole.cpp INTERNAL
               LIBS mvfit_camera mvfit_model)
