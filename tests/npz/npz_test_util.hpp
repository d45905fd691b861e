// Shared helpers of the npz white-box tests. Include after every mvfit header:
// cmocka defines a fail() macro that would clash with mvfit::fail.
#pragma once

#include <cstring>
#include <functional>
#include <string>

#include "core/common/error.hpp"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

extern std::string g_fix, g_out;  // fixture dir (numpy-written), output dir

// Runs f and checks it throws mvfit::Error with `code` and a message holding `needle`.
inline void expect_error(const std::function<void()>& f, mvfit::Errc code, const char* needle) {
  try {
    f();
  } catch (const mvfit::Error& e) {
    if (int(e.code()) != int(code) || (needle && !std::strstr(e.what(), needle)))
      fail_msg("got code %d '%s', expected code %d with '%s'", int(e.code()), e.what(), int(code),
               needle ? needle : "");
    return;
  }
  fail_msg("no error thrown, expected code %d", int(code));
}
