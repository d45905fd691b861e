// The real data in ../shared/data for C++ cmocka tests: the macros and
// mvfit_test_exit() of shared_data.h (a missing file fails under
// MVFIT_REQUIRE_SHARED_DATA=1, else ctest reports the suite "Skipped").
#pragma once

#include "common/shared_data.h"
