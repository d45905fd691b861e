/*
 * mvfit/version.h - the library's version: the one source of truth.
 *
 * CMakeLists.txt reads these three macros to set the project version and the
 * shared library's SOVERSION (= MVFIT_VERSION_MAJOR).
 */
#ifndef MVFIT_VERSION_H
#define MVFIT_VERSION_H

#define MVFIT_VERSION_MAJOR 0
#define MVFIT_VERSION_MINOR 1
#define MVFIT_VERSION_PATCH 0
#define MVFIT_VERSION_STRING "0.1.0"

/* One integer that orders versions: major * 10000 + minor * 100 + patch. */
#define MVFIT_VERSION_NUMBER \
  (MVFIT_VERSION_MAJOR * 10000 + MVFIT_VERSION_MINOR * 100 + MVFIT_VERSION_PATCH)

#endif /* MVFIT_VERSION_H */
