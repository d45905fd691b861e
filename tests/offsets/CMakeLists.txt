# Shift vectors (mvfit/offsets.h): the core math (learning recovers planted
# offsets, applying follows the bones), the file readers and writers, and the
# C API with its errors on bad ground-truth, map and offsets files.
mvfit_add_test(test_offsets_core SOURCES test_offsets_core.cpp INTERNAL LIBS mvfit_offsets mvfit_model)
mvfit_add_test(test_offsets_io SOURCES test_offsets_io.cpp INTERNAL LIBS mvfit_offsets)
mvfit_add_test(test_offsets_capi SOURCES test_offsets_capi.c)
