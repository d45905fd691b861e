# Multi-person capture: association across views, tracking, one body per
# person (src/core/multi); white-box suites on synthetic scenes.
mvfit_add_test(test_associate SOURCES test_associate.cpp INTERNAL LIBS mvfit_multi)
mvfit_add_test(test_tracker SOURCES test_tracker.cpp INTERNAL LIBS mvfit_multi)
mvfit_add_test(test_multi_capi SOURCES test_multi_capi.c LIBS m TIMEOUT 300)
mvfit_add_test(test_shelf_multi SOURCES test_shelf_multi.cpp)
