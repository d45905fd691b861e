// Thread-local last error, version queries and the log callback.
#include <string>

#include "capi/guard.hpp"
#include "core/common/log.hpp"
#include "mvfit/common.h"

namespace mvfit::capi {
namespace {

struct LastError {
  std::string message = "no error";
  mvfit_error view{MVFIT_OK, 0, nullptr};
};

LastError& last() {
  thread_local LastError e;
  return e;
}

}  // namespace

int set_error(int code, const std::string& message) noexcept {
  LastError& e = last();
  try {
    e.message = message;
  } catch (...) {
    e.message.clear();  // keep the code even if the message cannot be stored
  }
  e.view.code = code;
  return code;
}

}  // namespace mvfit::capi

#define MVFIT_SAME(c, e) static_assert(static_cast<int>(mvfit::Errc::e) == c, #c " mismatch")
MVFIT_SAME(MVFIT_OK, ok);
MVFIT_SAME(MVFIT_EINVAL, inval);
MVFIT_SAME(MVFIT_ENOMEM, nomem);
MVFIT_SAME(MVFIT_EIO, io);
MVFIT_SAME(MVFIT_EFORMAT, format);
MVFIT_SAME(MVFIT_ETRUNCATED, truncated);
MVFIT_SAME(MVFIT_EMISSING, missing);
MVFIT_SAME(MVFIT_ESHAPE, shape);
MVFIT_SAME(MVFIT_ENONFINITE, nonfinite);
MVFIT_SAME(MVFIT_ETREE, tree);
MVFIT_SAME(MVFIT_EWEIGHTS, weights);
MVFIT_SAME(MVFIT_EVERSION, version);
MVFIT_SAME(MVFIT_EBUFSIZE, bufsize);
MVFIT_SAME(MVFIT_ENOTFOUND, notfound);
MVFIT_SAME(MVFIT_EDEGENERATE, degenerate);
MVFIT_SAME(MVFIT_ENODATA, nodata);
MVFIT_SAME(MVFIT_ESOLVER, solver);
MVFIT_SAME(MVFIT_EUNITS, units);
MVFIT_SAME(MVFIT_EINTERNAL, internal);
#undef MVFIT_SAME
static_assert(sizeof(mvfit_error) == 8 + sizeof(void*), "mvfit_error layout");

extern "C" {

const mvfit_error* mvfit_error_last(void) {
  auto& e = mvfit::capi::last();
  e.view.message = e.message.c_str();
  return &e.view;
}

void mvfit_error_clear(void) {
  auto& e = mvfit::capi::last();
  e.message = "no error";
  e.view.code = MVFIT_OK;
}

const char* mvfit_error_code_name(int code) {
  switch (code) {
    case MVFIT_OK: return "MVFIT_OK";
    case MVFIT_EINVAL: return "MVFIT_EINVAL";
    case MVFIT_ENOMEM: return "MVFIT_ENOMEM";
    case MVFIT_EIO: return "MVFIT_EIO";
    case MVFIT_EFORMAT: return "MVFIT_EFORMAT";
    case MVFIT_ETRUNCATED: return "MVFIT_ETRUNCATED";
    case MVFIT_EMISSING: return "MVFIT_EMISSING";
    case MVFIT_ESHAPE: return "MVFIT_ESHAPE";
    case MVFIT_ENONFINITE: return "MVFIT_ENONFINITE";
    case MVFIT_ETREE: return "MVFIT_ETREE";
    case MVFIT_EWEIGHTS: return "MVFIT_EWEIGHTS";
    case MVFIT_EVERSION: return "MVFIT_EVERSION";
    case MVFIT_EBUFSIZE: return "MVFIT_EBUFSIZE";
    case MVFIT_ENOTFOUND: return "MVFIT_ENOTFOUND";
    case MVFIT_EDEGENERATE: return "MVFIT_EDEGENERATE";
    case MVFIT_ENODATA: return "MVFIT_ENODATA";
    case MVFIT_ESOLVER: return "MVFIT_ESOLVER";
    case MVFIT_EUNITS: return "MVFIT_EUNITS";
    case MVFIT_EINTERNAL: return "MVFIT_EINTERNAL";
    default: return "MVFIT_EUNKNOWN";
  }
}

int mvfit_version(void) { return MVFIT_VERSION_NUMBER; }
const char* mvfit_version_string(void) { return MVFIT_VERSION_STRING; }
void mvfit_version_parts(int* major, int* minor, int* patch) {
  if (major) *major = MVFIT_VERSION_MAJOR;
  if (minor) *minor = MVFIT_VERSION_MINOR;
  if (patch) *patch = MVFIT_VERSION_PATCH;
}

int mvfit_log_set_callback(mvfit_log_fn fn, void* payload, int min_level) {
  return mvfit::capi::guard(__func__, [&] {
    MVFIT_CHECK_ARG(min_level >= MVFIT_LOG_DEBUG && min_level <= MVFIT_LOG_ERROR,
                    "min_level must be an mvfit_log_level");
    mvfit::log_set_sink(fn, payload, static_cast<mvfit::LogLevel>(min_level));
  });
}

}  // extern "C"
