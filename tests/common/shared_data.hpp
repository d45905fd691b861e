// The real data in ../shared/data (MVFIT_SHARED_DATA) for C++ cmocka tests:
// present in CI, maybe absent elsewhere, so tests that need it skip.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

namespace mvfit::testing {

// True if MVFIT_SHARED_DATA/<rel> exists.
inline bool shared_data_exists(const char* rel) {
  return std::filesystem::exists(std::string(MVFIT_SHARED_DATA) + "/" + rel);
}

}  // namespace mvfit::testing

// Skips the calling cmocka test, with a message, unless MVFIT_SHARED_DATA/<rel>
// exists. A macro because skip() longjmps out of the test: it must run where no
// std::string (or other object with a destructor) is alive, or ASan reports the
// leak. Use it first in the test, in a file that includes <cmocka.h>.
#define MVFIT_SKIP_WITHOUT_SHARED_DATA(rel)                                   \
  do {                                                                        \
    if (!mvfit::testing::shared_data_exists(rel)) {                           \
      std::printf("skipping: %s/%s is absent\n", MVFIT_SHARED_DATA, (rel));   \
      skip();                                                                 \
    }                                                                         \
  } while (0)
