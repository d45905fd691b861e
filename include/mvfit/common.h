/*
 * mvfit/common.h - export macro, version query, error model, logging.
 *
 * Conventions used by every mvfit header:
 *  - Functions return int: 0 (MVFIT_OK) on success, a negative mvfit_error_code on
 *    failure. The calling thread's last error (code and message) is then available
 *    from mvfit_error_last(). A successful call does not clear it.
 *  - Output parameters come first and are named `out`.
 *  - Opaque handles are created by *_new / *_load and released by *_free, which
 *    accepts NULL (nothing happens).
 *  - Options structs start with `unsigned int version`; initialise them with the
 *    matching MVFIT_*_OPTIONS_INIT macro or *_options_init(); fields are only ever
 *    appended. Passing NULL options means defaults.
 *  - Buffers are caller-allocated, row-major, with their layout documented and a
 *    capacity argument; a buffer that is too small yields MVFIT_EBUFSIZE.
 *  - Errors and the log callback are per thread / process as documented below.
 */
#ifndef MVFIT_COMMON_H
#define MVFIT_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "version.h"

#if defined(_WIN32)
#  if defined(MVFIT_BUILDING)
#    define MVFIT_EXTERN __declspec(dllexport)
#  else
#    define MVFIT_EXTERN __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define MVFIT_EXTERN __attribute__((visibility("default")))
#else
#  define MVFIT_EXTERN
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Error codes. Values are pinned: they never change between releases. */
typedef enum mvfit_error_code {
  MVFIT_OK = 0,
  MVFIT_EINVAL = -1,       /* invalid argument: NULL pointer, value out of range */
  MVFIT_ENOMEM = -2,       /* out of memory */
  MVFIT_EIO = -3,          /* a file cannot be opened, read or written */
  MVFIT_EFORMAT = -4,      /* input is not in the expected format (parse error) */
  MVFIT_ETRUNCATED = -5,   /* input ends before it should */
  MVFIT_EMISSING = -6,     /* a required key, field or table is missing */
  MVFIT_ESHAPE = -7,       /* an array has the wrong shape, size or type */
  MVFIT_ENONFINITE = -8,   /* NaN or Inf where a finite value is required */
  MVFIT_ETREE = -9,        /* kinematic parents do not form a tree rooted at joint 0 */
  MVFIT_EWEIGHTS = -10,    /* skinning-weight rows do not sum to 1 (+-1e-3) */
  MVFIT_EVERSION = -11,    /* unsupported options-struct version */
  MVFIT_EBUFSIZE = -12,    /* a caller buffer is too small */
  MVFIT_ENOTFOUND = -13,   /* a named item (landmark, camera, layout...) does not exist */
  MVFIT_EDEGENERATE = -14, /* degenerate geometry (coincident rays, point behind cameras) */
  MVFIT_ENODATA = -15,     /* not enough observations to do the job */
  MVFIT_ESOLVER = -16,     /* the numerical solver failed */
  MVFIT_EUNITS = -17,      /* units of an input cannot be determined or converted */
  MVFIT_EINTERNAL = -100,  /* unexpected internal error (a bug: please report it) */
  MVFIT_ERROR_CODE_FORCE32 = 0x7FFFFFFF
} mvfit_error_code;

/* The last error of the calling thread. */
typedef struct mvfit_error {
  int32_t code;        /* an mvfit_error_code; MVFIT_OK if no error happened yet */
  int32_t reserved_;   /* padding; always 0 */
  const char *message; /* UTF-8, never NULL, owned by the library; valid until the
                          next failing mvfit call on this thread */
} mvfit_error;

/* Never NULL. Thread-local: each thread sees its own last error. */
MVFIT_EXTERN const mvfit_error *mvfit_error_last(void);

/* Resets the calling thread's last error to MVFIT_OK / "no error". */
MVFIT_EXTERN void mvfit_error_clear(void);

/* Symbolic name of a code ("MVFIT_EIO"); "MVFIT_EUNKNOWN" for unknown values.
 * Never NULL, static storage. */
MVFIT_EXTERN const char *mvfit_error_code_name(int code);

/* Runtime version: MVFIT_VERSION_NUMBER of the loaded library, and its string. */
MVFIT_EXTERN int mvfit_version(void);
MVFIT_EXTERN const char *mvfit_version_string(void);
/* Components of the runtime version; any pointer may be NULL. */
MVFIT_EXTERN void mvfit_version_parts(int *major, int *minor, int *patch);

/* Log levels of messages the library emits (warnings such as an unattached
 * landmark). */
typedef enum mvfit_log_level {
  MVFIT_LOG_DEBUG = 0,
  MVFIT_LOG_INFO = 1,
  MVFIT_LOG_WARNING = 2,
  MVFIT_LOG_ERROR = 3,
  MVFIT_LOG_LEVEL_FORCE32 = 0x7FFFFFFF
} mvfit_log_level;

typedef void (*mvfit_log_fn)(int level, const char *message, void *payload);

/* Installs a process-wide log callback (NULL restores the default, which writes
 * warnings and errors to stderr). Messages below min_level are dropped. The
 * callback may be called from any thread that calls into mvfit. */
MVFIT_EXTERN int mvfit_log_set_callback(mvfit_log_fn fn, void *payload, int min_level);

#ifdef __cplusplus
}
#endif

#endif /* MVFIT_COMMON_H */
