// The C shim's exception guard: every exported function runs its body through
// guard(), so no exception crosses the C ABI and every failure sets the
// thread-local last error.
#pragma once

#include <cmath>
#include <new>
#include <string>

#include "core/common/error.hpp"
#include "mvfit/common.h"

namespace mvfit::capi {

// Sets the calling thread's last error and returns code (for `return set_error(...)`).
int set_error(int code, const std::string& message) noexcept;

// Argument checks that read as one line at the top of shim functions.
#define MVFIT_CHECK_ARG(cond, msg) \
  do {                               \
    if (!(cond)) ::mvfit::fail(::mvfit::Errc::inval, (msg)); \
  } while (0)
#define MVFIT_CHECK_NOT_NULL(ptr) MVFIT_CHECK_ARG((ptr) != nullptr, #ptr " must not be NULL")

// Fails with MVFIT_ENONFINITE naming what[k] unless the n values are finite.
inline void require_finite(const double* v, size_t n, const char* what) {
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(v[k]))
      ::mvfit::fail(::mvfit::Errc::nonfinite, std::string(what) + "[" + std::to_string(k) + "] is not finite");
}

template <class F>
int guard(const char* function, F&& body) noexcept {
  try {
    body();
    return MVFIT_OK;
  } catch (const mvfit::Error& e) {
    return set_error(static_cast<int>(e.code()), std::string(function) + ": " + e.what());
  } catch (const std::bad_alloc&) {
    return set_error(MVFIT_ENOMEM, std::string(function) + ": out of memory");
  } catch (const std::exception& e) {
    return set_error(MVFIT_EINTERNAL, std::string(function) + ": internal error: " + e.what());
  } catch (...) {
    return set_error(MVFIT_EINTERNAL, std::string(function) + ": unknown internal error");
  }
}

}  // namespace mvfit::capi
